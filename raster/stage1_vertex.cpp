#include "raster/stage1_vertex.h"

namespace sl::raster {

void shadeVertices(const DrawCall& call, uint32_t begin, uint32_t end, std::span<VertexOut> out) {
  for (uint32_t i = begin; i < end; ++i) {
    VertexOut& v = out[i];
    v = VertexOut{};
    call.vertexShader(i, v);
  }
}

}  // namespace sl::raster
