#include "raster/stage5_coverage.h"

#include <algorithm>

#include "raster/stage6_fragment.h"

namespace sl::raster {

namespace {

struct Fragment {
  int x, y;
  int64_t edge[3];  // unbiased edge function values (barycentric numerators)
};

float fragmentDepth(const DrawExecution& draw, const SetupTriangle& t, int x, int y) {
  const double cx = x + double(kPixelCenterOffset), cy = y + double(kPixelCenterOffset);
  float depth = float(t.depthAtV0 + t.dDepthDx * (cx - t.x0) + t.dDepthDy * (cy - t.y0));
  // Depth clamp clamps to the depth range (GL 4.5 §13.7). The depth buffer
  // is DEPTH_COMPONENT32F as ARB_depth_buffer_float defines it (values in
  // [0, 1], unlike NV_depth_buffer_float's unclamped range), so the offset
  // depth is clamped to [0, 1] before the test and the write.
  if (draw.setup.clip.depthClamp) depth = std::clamp(depth, draw.depthClampMin, draw.depthClampMax);
  return std::clamp(depth, 0.0f, 1.0f);
}

// Perspective-correct varyings (GL 4.5 §14.6.1 equation 14.9): weights are
// the screen-space barycentrics divided by each vertex's w, renormalised.
void interpolateVaryings(const DrawExecution& draw, const SetupTriangle& t, const float* vertexVaryings,
                         const Fragment& f, float* out) {
  const double invArea = 1.0 / double(t.area2);
  double b[3];
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    b[i] = double(f.edge[i]) * invArea * double(t.invW[i]);
    sum += b[i];
  }
  const double norm = 1.0 / sum;
  const int n = draw.call->varyingCount;
  for (int k = 0; k < n; ++k) {
    out[k] = float((b[0] * vertexVaryings[k] + b[1] * vertexVaryings[n + k] + b[2] * vertexVaryings[2 * n + k]) * norm);
  }
}

// One fragment through stage 6.
void processFragment(const DrawExecution& draw, const SetupTriangle& t, const float* vertexVaryings,
                     const Fragment& f, Framebuffer& fb, RasterStats& stats) {
  const DrawCall& call = *draw.call;
  const RenderState& state = call.state;
  const size_t pixel = fb.pixelIndex(f.x, f.y);
  const float depth = fragmentDepth(draw, t, f.x, f.y);
  const bool shade = bool(call.fragmentShader) && fb.colorTargetCount() > 0;

  FragmentOut out;
  bool shaded = false;
  auto runShader = [&]() -> bool {
    float varyings[kMaxVaryings];
    interpolateVaryings(draw, t, vertexVaryings, f, varyings);
    FragmentIn in{f.x, f.y, depth, t.frontFacing, t.primitiveId, varyings};
    shaded = true;
    return call.fragmentShader(in, out);
  };
  // Late tests: a shader that may discard runs first, and a discarded
  // fragment changes nothing (GL 4.5 §15.2.4 and §17.3, early tests only
  // where they cannot change the result).
  if (call.shaderMayDiscard && call.fragmentShader && !runShader()) return;

  // Stencil test, then depth test, then the stencil update for the outcome.
  // No stencil buffer: the test passes and nothing is written (§17.3.5);
  // no depth buffer: the depth test passes (§17.3.6).
  const bool stencilOn = state.stencil.enabled && fb.hasStencil();
  const bool depthOn = state.depth.testEnabled && fb.hasDepth();
  const StencilFace& face = t.frontFacing ? state.stencil.front : state.stencil.back;
  if (stencilOn) {
    uint8_t& stored = fb.stencil()[pixel];
    if (!stencilTest(face, stored)) {
      const uint8_t updated = applyStencilOp(face.stencilFail, face, stored);
      stats.stencilWrites += updated != stored;
      stored = updated;
      return;
    }
  }
  const bool depthPass = !depthOn || compare<float>(state.depth.func, depth, fb.depth()[pixel]);
  if (stencilOn) {
    uint8_t& stored = fb.stencil()[pixel];
    const uint8_t updated = applyStencilOp(depthPass ? face.depthPass : face.depthFail, face, stored);
    stats.stencilWrites += updated != stored;
    stored = updated;
  }
  if (!depthPass) return;
  if (depthOn && state.depth.writeMask) fb.depth()[pixel] = depth;
  ++stats.fragmentsPassed;

  if (!shade) return;
  if (!shaded && !runShader()) return;  // cannot discard here: shaderMayDiscard was false
  for (int target = 0; target < fb.colorTargetCount(); ++target) {
    glm::vec4& dst = fb.color(target)[pixel];
    dst = applyColorMask(state.colorMask, blend(state.blend, out.color[size_t(target)], dst), dst);
  }
}

}  // namespace

void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats) {
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  for (int y = ya; y <= yb; ++y) {
    // Biased edge values: covered when all three are >= 0.
    int64_t e[3];
    for (int i = 0; i < 3; ++i) e[i] = t.stepX[i] * xa + t.stepY[i] * y + t.offset[i] - t.bias[i];
    for (int x = xa; x <= xb; ++x) {
      if ((e[0] | e[1] | e[2]) >= 0) {
        ++stats.fragmentsCovered;
        const Fragment f{x, y, {e[0] + t.bias[0], e[1] + t.bias[1], e[2] + t.bias[2]}};
        processFragment(draw, t, triangleVaryings, f, fb, stats);
      }
      for (int i = 0; i < 3; ++i) e[i] += t.stepX[i];
    }
  }
}

}  // namespace sl::raster
