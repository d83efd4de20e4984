// Stage 5: coverage within one tile, and the fragments it makes.
//
// For each pixel of the triangle's bounds inside the tile, the three exact
// edge functions say whether the pixel centre is covered; integer stepping
// along a row is exact, so the result does not depend on where a tile starts.
// Depth and varyings are evaluated per pixel from the triangle's own
// reference point, never accumulated, for the same reason.
// Each covered pixel then goes through stage6 (per-fragment operations).
#pragma once

#include "raster/stage3_setup.h"

namespace sl::raster {

struct TileRect {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

// Everything the tile loop needs of one draw, frozen at submit.
struct DrawExecution {
  const DrawCall* call = nullptr;
  SetupContext setup;
  float depthClampMin = 0.0f, depthClampMax = 1.0f;
};

// The fast path: exact covered spans per row, and a specialised loop for
// depth-only fragments.
void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats);

// The reference path: every pixel of the bounds tested on its own, every
// fragment through the general per-fragment code. Slower, obviously right;
// RasterConfig::referencePath selects it, and a test checks that both give
// the same bytes.
void rasterizeTriangleReference(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                                const TileRect& tile, Framebuffer& fb, RasterStats& stats);

}  // namespace sl::raster
