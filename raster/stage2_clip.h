// Stage 2: primitive clipping in homogeneous clip space (GL 4.5 §13.5), then
// perspective division and the viewport transformation (§13.8).
//
// The clip volume is -w <= x, y <= w and -w <= z <= w (or 0 <= z <= w with
// DepthMode::ZeroToOne), intersected with the half-spaces clipDistance[i] >= 0
// of the enabled user planes. Depth clamp removes the near and far planes.
// x and y are not clipped to the viewport but to a much larger guard band;
// the rasterizer only visits pixels inside the viewport, which gives the same
// fragments without the cost, and precision loss, of clipping every triangle
// that crosses a screen edge.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "raster/rasterizer.h"

namespace sl::raster {

// Every clip plane adds at most one vertex to a convex polygon.
inline constexpr int kClipPlaneCount = 1 + 2 + 4 + kMaxClipPlanes;  // w>0, near/far, guard, user
inline constexpr int kMaxPolygonVertices = 3 + kClipPlaneCount;

struct ClipContext {
  uint8_t userPlanes = 0;    // enabled clip distances
  bool depthClamp = false;
  DepthMode depthMode = DepthMode::NegativeOneToOne;
  int varyingCount = 0;
  // Guard band half-extent in NDC units: |x_ndc| <= guardX keeps the window
  // coordinate inside kGuardBandPixels of the viewport.
  double guardX = 1.0, guardY = 1.0;
  // Viewport in image coordinates (y down from the top row).
  double viewportX = 0, viewportTopY = 0, viewportWidth = 1, viewportHeight = 1;
  float depthNear = 0.0f, depthFar = 1.0f;
};

ClipContext makeClipContext(const RenderState& state, int varyingCount, int framebufferWidth,
                            int framebufferHeight);

// A convex polygon in clip space: the triangle after clipping.
struct ClippedPolygon {
  int count = 0;
  std::array<VertexOut, kMaxPolygonVertices> vertices;
};

enum class ClipResult { Inside, Clipped, Outside };

// Which clip planes the vertex lies outside of (bit set = outside): a
// triangle needs clipping only when one of its corners has a bit set. The
// definition, plane by plane; stage 1 finds the same bits for a block of
// vertices at once (toWindowBlock, below).
uint32_t vertexOutcode(const ClipContext& ctx, const VertexOut& v);

// Clips triangle (a, b, c) given their outcodes. On Inside the polygon is not written (use the
// input vertices); on Clipped it holds the clipped polygon, in the input's
// winding order; on Outside nothing remains.
ClipResult clipTriangle(const ClipContext& ctx, const VertexOut& a, const VertexOut& b,
                        const VertexOut& c, uint32_t codeA, uint32_t codeB, uint32_t codeC,
                        ClippedPolygon& polygon);

// A vertex after perspective division and viewport transformation.
struct WindowVertex {
  double x = 0, y = 0;   // image coordinates in pixels, y down
  float depth = 0;       // window depth z_w in the depth range
  float invW = 1;        // 1 / w_clip, for perspective-correct interpolation
};

// Returns false when the division is not finite (a NaN or infinite input).
// Inline: stage 1 calls it for every vertex, and a call per vertex cost
// more than its arithmetic.
inline bool toWindow(const ClipContext& ctx, const VertexOut& v, WindowVertex& out) {
  // Perspective division (GL 4.5 §13.6) in double, then the viewport
  // transformation (§13.8): x_w = (p_x / 2) x_d + o_x, z_w from the depth
  // range and clip-control depth mode.
  const double invW = 1.0 / double(v.clip.w);
  // Every vertex lies inside the guard band by clipping, but a vertex made
  // on the w > 0 plane has a w near 1e-30, where the float rounding of its
  // interpolated x and y is vastly larger than w: x / w could reach 1e20
  // and overflow the fixed-point budget (conventions.h). Such a vertex is
  // moved back onto the band it belongs to (found by fuzz_raster).
  const double xNdc = std::clamp(double(v.clip.x) * invW, -ctx.guardX, ctx.guardX),
               yNdc = std::clamp(double(v.clip.y) * invW, -ctx.guardY, ctx.guardY),
               zNdc = double(v.clip.z) * invW;
  out.x = ctx.viewportX + (xNdc + 1.0) * 0.5 * ctx.viewportWidth;
  // y_ndc = +1 is the top of the viewport, which is its first image row.
  out.y = ctx.viewportTopY + (1.0 - yNdc) * 0.5 * ctx.viewportHeight;
  const double n = ctx.depthNear, f = ctx.depthFar;
  const double zWindow = ctx.depthMode == DepthMode::ZeroToOne ? (f - n) * zNdc + n
                                                               : 0.5 * (f - n) * zNdc + 0.5 * (n + f);
  out.depth = float(zWindow);
  out.invW = float(invW);
  return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(zWindow) && std::isfinite(invW);
}

// Stage 1's fixed-function work after the shader, for a block of vertices
// at once: of each, its outcode as vertexOutcode gives it and, when that is
// 0, its window position as toWindow gives it, snapped as snapToSubpixels
// snaps it. The same bits, computed a coordinate at a time across the block,
// so that the loops vectorise (SL_SIMD_CLONES): vertex by vertex, with a call
// for the outcode and one for llround, this was about 145 instructions a
// vertex, and is now 48 (zdm2's camera pass, both passes' vertices: 896 to
// 844 M instructions a frame).
inline constexpr int kWindowBlockSize = 64;
struct WindowBlock {
  std::array<uint32_t, kWindowBlockSize> outcode;
  std::array<uint8_t, kWindowBlockSize> finite;  // outcode 0 and toWindow true
  // Where finite: the snapped position (integers, in 1/kSubpixelScale
  // pixels), window depth and 1/w.
  std::array<double, kWindowBlockSize> subpixelX, subpixelY;
  std::array<float, kWindowBlockSize> depth, invW;
};
void toWindowBlock(const ClipContext& ctx, const VertexOut* vertices, int count, WindowBlock& out);

}  // namespace sl::raster
