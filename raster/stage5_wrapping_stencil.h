// Stage 5 for shadow volumes' stencil passes: a shader-less draw whose face
// always passes the stencil test and wraps the count by constant steps on
// both depth outcomes (INCR_WRAP, DECR_WRAP or KEEP), with the depth test on.
// The triangle's rows are walked without a division per row (stage5_spans.h)
// and, with the tile's depth bounds, a triangle that passes or fails the
// depth test everywhere takes one stencil step everywhere.
#pragma once

#include <span>

#include "raster/stage5_coverage.h"

namespace sl::raster {

// Rasterizes the triangle within the tile and returns true when the draw's
// face for it is such a pass (the stencil and depth tests on, no shader
// run); returns false, having done nothing, otherwise.
bool rasterizeWrappingStencil(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile,
                              TileDepthBounds* depthBounds, Framebuffer& fb, RasterStats& stats);

// Whether every triangle of a draw is drawn so: both faces are such faces.
bool drawsWrappingStencil(const DrawCall& call, const Framebuffer& fb);

// Such a draw's triangles in a tile's bin of one chunk: each
// triangles[entries[k]], in order, drawn as rasterizeWrappingStencil draws it.
void rasterizeWrappingStencilBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                                 std::span<const uint32_t> entries, const TileRect& tile,
                                 TileDepthBounds* depthBounds, Framebuffer& fb, RasterStats& stats);

}  // namespace sl::raster
