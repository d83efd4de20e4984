#include "raster/stage1_vertex.h"

#include <cstring>

namespace sl::raster {

void shadeVertices(const DrawCall& call, uint32_t begin, uint32_t end, std::span<VertexOut> out) {
  // Each output starts as the defaults the shader may leave, copied from a
  // constant: GCC 12 makes `v = VertexOut{}` a `rep stos`, whose start-up
  // cost per 112-byte vertex was most of this loop's time.
  static constexpr VertexOut kDefaults{};
  for (uint32_t i = begin; i < end; ++i) {
    VertexOut& v = out[i];
    std::memcpy(&v, &kDefaults, sizeof v);
    call.vertexShader(i, v);
  }
}

}  // namespace sl::raster
