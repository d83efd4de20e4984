// libFuzzer target: the rasterizer on arbitrary triangles and render state.
// The bytes become clip-space vertices (any float, NaN and infinities
// included), indices (in range or not) and a RenderState. Contract: no
// crash, no sanitizer report, no NaN in the depth buffer, depth in [0, 1],
// and the same bytes with 1 and 3 threads.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "raster/rasterizer.h"

namespace {

using namespace sl::raster;

struct Reader {
  const uint8_t* data;
  size_t size;
  size_t at = 0;
  template <typename T>
  T next() {
    T value{};
    if (at + sizeof(T) <= size) {
      std::memcpy(&value, data + at, sizeof(T));
      at += sizeof(T);
    }
    return value;
  }
};

RenderState readState(Reader& in) {
  RenderState s;
  const uint32_t bits = in.next<uint32_t>();
  s.depth.testEnabled = bits & 1;
  s.depth.func = CompareFunc((bits >> 1) & 7);
  s.depth.writeMask = bits & 16;
  s.depth.clamp = bits & 32;
  s.stencil.enabled = bits & 64;
  s.stencil.front.func = CompareFunc((bits >> 7) & 7);
  s.stencil.front.depthPass = StencilOp((bits >> 10) & 7);
  s.stencil.front.depthFail = StencilOp((bits >> 13) & 7);
  s.stencil.back = s.stencil.front;
  s.stencil.back.depthPass = StencilOp((bits >> 16) & 7);
  s.cull.enabled = bits & (1u << 19);
  s.cull.face = CullFace(((bits >> 20) & 3) % 3);
  s.polygonOffset.fillEnabled = bits & (1u << 22);
  s.polygonOffset.factor = in.next<float>();
  s.polygonOffset.units = in.next<float>();
  s.clipDistanceEnabled = in.next<uint8_t>();
  s.depthMode = (bits & (1u << 23)) ? DepthMode::ZeroToOne : DepthMode::NegativeOneToOne;
  return s;
}

std::vector<float> render(const RenderState& state, const std::vector<VertexOut>& vertices,
                          const std::vector<uint32_t>& indices, int threads, std::vector<uint8_t>& stencil) {
  Framebuffer fb({37, 23, 0, true, true});
  Rasterizer rast(RasterConfig{threads, 8});
  DrawCall call;
  call.state = state;
  call.vertexCount = uint32_t(vertices.size());
  call.indices = indices;
  call.vertexShader = [&vertices](uint32_t i, VertexOut& out) { out = vertices[i]; };
  rast.draw(fb, std::move(call));
  rast.finish();
  stencil = fb.stencil();
  return fb.depth();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in{data, size};
  const RenderState state = readState(in);
  const size_t vertexCount = std::min<size_t>(in.next<uint8_t>(), 64);
  std::vector<VertexOut> vertices(vertexCount);
  for (VertexOut& v : vertices) {
    for (int c = 0; c < 4; ++c) v.clip[c] = in.next<float>();
    for (int c = 0; c < 2; ++c) v.clipDistance[size_t(c)] = in.next<float>();
  }
  std::vector<uint32_t> indices(std::min<size_t>(in.next<uint8_t>(), 96));
  for (uint32_t& i : indices) i = in.next<uint8_t>();
  if (vertexCount == 0) return 0;
  std::vector<uint8_t> stencil1, stencil3;
  const std::vector<float> depth1 = render(state, vertices, indices, 1, stencil1);
  const std::vector<float> depth3 = render(state, vertices, indices, 3, stencil3);
  for (const float d : depth1)
    if (!(d >= 0.0f && d <= 1.0f)) std::abort();
  if (std::memcmp(depth1.data(), depth3.data(), depth1.size() * sizeof(float)) != 0 || stencil1 != stencil3) std::abort();
  return 0;
}
