// Stage 5: coverage within one tile, and the fragments it makes.
//
// For each pixel of the triangle's bounds inside the tile, the three exact
// edge functions say whether the pixel centre is covered; integer stepping
// along a row is exact, so the result does not depend on where a tile starts.
// Depth and varyings are evaluated per pixel from the triangle's own
// reference point, never accumulated, for the same reason.
// Each covered pixel then goes through stage6 (per-fragment operations).
#pragma once

#include <limits>

#include "raster/stage3_setup.h"

namespace sl::raster {

struct TileRect {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

// Everything the tile loop needs of one draw, frozen at submit.
struct DrawExecution {
  const DrawCall* call = nullptr;
  SetupContext setup;
  // Depth clamp's range (GL 4.5 §13.7); without depth clamp (-inf, inf),
  // which leaves every depth as it is, so the clamp needs no branch.
  float depthClampMin = -std::numeric_limits<float>::infinity();
  float depthClampMax = std::numeric_limits<float>::infinity();
};

// The fast path: exact covered spans per row, and a specialised loop per
// kind of span: depth-only, stencil-only, shadow volumes' wrapping stencil,
// and shaded with early tests.
void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats);

// The reference path: every pixel of the bounds tested on its own, every
// fragment through the general per-fragment code. Slower, obviously right;
// RasterConfig::referencePath selects it, and a test checks that both give
// the same bytes.
void rasterizeTriangleReference(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                                const TileRect& tile, Framebuffer& fb, RasterStats& stats);

}  // namespace sl::raster
