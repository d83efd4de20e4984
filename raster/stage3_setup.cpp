#include "raster/stage3_setup.h"

#include <algorithm>
#include <cmath>

namespace sl::raster {

SetupContext makeSetupContext(const RenderState& state, int varyingCount, int fbWidth, int fbHeight) {
  SetupContext ctx;
  ctx.clip = makeClipContext(state, varyingCount, fbWidth, fbHeight);
  ctx.cull = state.cull;
  ctx.polygonOffset = state.polygonOffset;
  const double vx = ctx.clip.viewportX, vy = ctx.clip.viewportTopY;
  ctx.boundsMinX = int32_t(std::max(0.0, vx));
  ctx.boundsMinY = int32_t(std::max(0.0, vy));
  ctx.boundsMaxX = int32_t(std::min(double(fbWidth), vx + ctx.clip.viewportWidth)) - 1;
  ctx.boundsMaxY = int32_t(std::min(double(fbHeight), vy + ctx.clip.viewportHeight)) - 1;
  return ctx;
}

double minimumResolvableDepthDifference(float maxDepth) {
  // frexp gives maxDepth = m * 2^k with m in [0.5, 1): the IEEE exponent is
  // e = k - 1, so r = 2^(k - 24). Depth 0 has no exponent; use the smallest
  // normal float's, the finest difference the buffer can hold near zero.
  if (!(maxDepth > 0.0f)) return std::ldexp(1.0, -126 - 23);
  int k = 0;
  std::frexp(maxDepth, &k);
  return std::ldexp(1.0, k - 24);
}

}  // namespace sl::raster
