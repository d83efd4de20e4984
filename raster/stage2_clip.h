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

#include <array>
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

// Which clip planes the vertex lies outside of (bit set = outside). Computed
// once per vertex after shading; a triangle needs clipping only when one of
// its corners has a bit set.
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
bool toWindow(const ClipContext& ctx, const VertexOut& v, WindowVertex& out);

}  // namespace sl::raster
