#include "raster/stage2_clip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "raster/simd_dispatch.h"

namespace sl::raster {

namespace {

// Plane numbering: 0 is w > 0, 1 near, 2 far, 3..6 the guard band, 7.. user.
constexpr int kPlaneW = 0, kPlaneNear = 1, kPlaneFar = 2, kPlaneGuard = 3, kPlaneUser = 7;
static_assert(kPlaneUser + kMaxClipPlanes == kClipPlaneCount);

// Points with w this small are treated as at (or behind) the eye: no visible
// point has w <= 0, and dividing by a w of zero would make NaN.
constexpr float kMinClipW = 1e-30f;

float planeDistance(const ClipContext& ctx, int plane, const VertexOut& v) {
  const glm::vec4& p = v.clip;
  switch (plane) {
    case kPlaneW: return p.w - kMinClipW;
    case kPlaneNear: return ctx.depthMode == DepthMode::ZeroToOne ? p.z : p.z + p.w;
    case kPlaneFar: return p.w - p.z;
    case kPlaneGuard + 0: return float(ctx.guardX) * p.w + p.x;
    case kPlaneGuard + 1: return float(ctx.guardX) * p.w - p.x;
    case kPlaneGuard + 2: return float(ctx.guardY) * p.w + p.y;
    case kPlaneGuard + 3: return float(ctx.guardY) * p.w - p.y;
    default: return v.clipDistance[plane - kPlaneUser];
  }
}

uint32_t activePlanes(const ClipContext& ctx) {
  uint32_t planes = (1u << kPlaneW) | (0xFu << kPlaneGuard);
  if (!ctx.depthClamp) planes |= (1u << kPlaneNear) | (1u << kPlaneFar);
  planes |= uint32_t(ctx.userPlanes) << kPlaneUser;
  return planes;
}

// The intersection of edge (inside, outside) with a plane. Always computed
// from the inside vertex towards the outside one, so that the two triangles
// sharing an edge make bit-identical new vertices: no cracks after clipping.
void intersect(const ClipContext& ctx, const VertexOut& in, float dIn, const VertexOut& out,
               float dOut, VertexOut& result) {
  const float t = dIn / (dIn - dOut);
  auto lerp = [t](float a, float b) { return a + t * (b - a); };
  for (int i = 0; i < 4; ++i) result.clip[i] = lerp(in.clip[i], out.clip[i]);
  for (int i = 0; i < kMaxClipPlanes; ++i) result.clipDistance[i] = lerp(in.clipDistance[i], out.clipDistance[i]);
  for (int i = 0; i < ctx.varyingCount; ++i) result.varyings[i] = lerp(in.varyings[i], out.varyings[i]);
}

// Sutherland-Hodgman against one plane.
int clipAgainstPlane(const ClipContext& ctx, int plane, const VertexOut* src, int count, VertexOut* dst) {
  int written = 0;
  for (int i = 0; i < count; ++i) {
    const VertexOut& cur = src[i];
    const VertexOut& next = src[(i + 1) % count];
    const float dCur = planeDistance(ctx, plane, cur);
    const float dNext = planeDistance(ctx, plane, next);
    const bool curIn = dCur >= 0.0f, nextIn = dNext >= 0.0f;
    if (curIn) dst[written++] = cur;
    if (curIn && !nextIn) intersect(ctx, cur, dCur, next, dNext, dst[written++]);
    if (!curIn && nextIn) intersect(ctx, next, dNext, cur, dCur, dst[written++]);
  }
  return written;
}

}  // namespace

ClipContext makeClipContext(const RenderState& state, int varyingCount, int fbWidth, int fbHeight) {
  ClipContext ctx;
  ctx.userPlanes = state.clipDistanceEnabled;
  ctx.depthClamp = state.depth.clamp;
  ctx.depthMode = state.depthMode;
  ctx.varyingCount = varyingCount;
  const Viewport& vp = state.viewport;
  const bool whole = vp.width <= 0 || vp.height <= 0;
  const double vx = whole ? 0 : vp.x, vyGl = whole ? 0 : vp.y;
  const double vw = whole ? fbWidth : vp.width, vh = whole ? fbHeight : vp.height;
  ctx.viewportX = vx;
  ctx.viewportWidth = vw;
  ctx.viewportHeight = vh;
  // GL's viewport origin is its bottom-left corner; image rows count from the top.
  ctx.viewportTopY = double(fbHeight) - (vyGl + vh);
  ctx.guardX = 1.0 + 2.0 * kGuardBandPixels / vw;
  ctx.guardY = 1.0 + 2.0 * kGuardBandPixels / vh;
  ctx.depthNear = state.depthRange.nearValue;
  ctx.depthFar = state.depthRange.farValue;
  return ctx;
}

uint32_t vertexOutcode(const ClipContext& ctx, const VertexOut& v) {
  uint32_t code = 0;
  for (uint32_t planes = activePlanes(ctx); planes; planes &= planes - 1) {
    const int plane = __builtin_ctz(planes);
    code |= uint32_t(!(planeDistance(ctx, plane, v) >= 0.0f)) << plane;  // NaN is outside
  }
  return code;
}

// std::isfinite, as a comparison that vectorises (NaN compares false).
bool isFinite(double v) { return std::abs(v) <= std::numeric_limits<double>::max(); }

SL_SIMD_CLONES void toWindowBlock(const ClipContext& ctx, const VertexOut* vertices, int count, WindowBlock& out) {
  // The clip positions, a coordinate to an array.
  std::array<float, kWindowBlockSize> x, y, z, w;
  for (int k = 0; k < count; ++k) {
    x[k] = vertices[k].clip.x;
    y[k] = vertices[k].clip.y;
    z[k] = vertices[k].clip.z;
    w[k] = vertices[k].clip.w;
  }

  // Outcodes: planeDistance's distances, outside where not >= 0 (NaN too).
  // Every plane's, the inactive masked off: no branch in the loop.
  const uint32_t planes = activePlanes(ctx);
  const bool zeroToOne = ctx.depthMode == DepthMode::ZeroToOne;
  const float guardX = float(ctx.guardX), guardY = float(ctx.guardY);
  for (int k = 0; k < count; ++k) {
    const float near = zeroToOne ? z[k] : z[k] + w[k];
    const float gx = guardX * w[k], gy = guardY * w[k];
    const uint32_t code = uint32_t(!(w[k] - kMinClipW >= 0.0f)) << kPlaneW |
                          uint32_t(!(near >= 0.0f)) << kPlaneNear | uint32_t(!(w[k] - z[k] >= 0.0f)) << kPlaneFar |
                          uint32_t(!(gx + x[k] >= 0.0f)) << kPlaneGuard |
                          uint32_t(!(gx - x[k] >= 0.0f)) << (kPlaneGuard + 1) |
                          uint32_t(!(gy + y[k] >= 0.0f)) << (kPlaneGuard + 2) |
                          uint32_t(!(gy - y[k] >= 0.0f)) << (kPlaneGuard + 3);
    out.outcode[k] = code & planes;
  }
  if (ctx.userPlanes) {
    for (int k = 0; k < count; ++k)
      for (int i = 0; i < kMaxClipPlanes; ++i)
        out.outcode[k] |= uint32_t(!(vertices[k].clipDistance[i] >= 0.0f)) << (kPlaneUser + i) & planes;
  }

  // toWindow's arithmetic, operation for operation. Its depth range mapping
  // in both modes is scale * z_ndc + offset, with these two constants.
  const double n = ctx.depthNear, f = ctx.depthFar;
  const double depthScale = zeroToOne ? f - n : 0.5 * (f - n), depthOffset = zeroToOne ? n : 0.5 * (n + f);
  // In locals, which the stores to `out` cannot alias.
  const double bandX = ctx.guardX, bandY = ctx.guardY, left = ctx.viewportX, top = ctx.viewportTopY;
  const double width = ctx.viewportWidth, height = ctx.viewportHeight;
  for (int k = 0; k < count; ++k) {
    const double invW = 1.0 / double(w[k]);
    const double xClip = double(x[k]) * invW, yClip = double(y[k]) * invW;
    // std::clamp's comparisons, which keep a NaN.
    const double xNdc = xClip < -bandX ? -bandX : (bandX < xClip ? bandX : xClip);
    const double yNdc = yClip < -bandY ? -bandY : (bandY < yClip ? bandY : yClip);
    const double windowX = left + (xNdc + 1.0) * 0.5 * width;
    const double windowY = top + (1.0 - yNdc) * 0.5 * height;
    const double zWindow = depthScale * (double(z[k]) * invW) + depthOffset;
    out.finite[k] = (out.outcode[k] == 0) & isFinite(windowX) & isFinite(windowY) & isFinite(zWindow) & isFinite(invW);
    out.subpixelX[k] = snapToSubpixels(windowX);
    out.subpixelY[k] = snapToSubpixels(windowY);
    out.depth[k] = float(zWindow);
    out.invW[k] = float(invW);
  }
}

ClipResult clipTriangle(const ClipContext& ctx, const VertexOut& a, const VertexOut& b,
                        const VertexOut& c, uint32_t codeA, uint32_t codeB, uint32_t codeC,
                        ClippedPolygon& polygon) {
  if ((codeA | codeB | codeC) == 0) return ClipResult::Inside;
  if (codeA & codeB & codeC) return ClipResult::Outside;

  // Clip against each plane some vertex is outside of, in a fixed order.
  std::array<VertexOut, kMaxPolygonVertices> scratch;
  VertexOut* src = polygon.vertices.data();
  VertexOut* dst = scratch.data();
  src[0] = a;
  src[1] = b;
  src[2] = c;
  int count = 3;
  for (uint32_t bits = codeA | codeB | codeC; bits; bits &= bits - 1) {
    count = clipAgainstPlane(ctx, __builtin_ctz(bits), src, count, dst);
    std::swap(src, dst);
    if (count < 3) return ClipResult::Outside;
  }
  if (src != polygon.vertices.data()) std::copy(src, src + count, polygon.vertices.data());
  polygon.count = count;
  return ClipResult::Clipped;
}

}  // namespace sl::raster
