// Stage 5 for the shadow maps' light passes: a draw with no shader to run
// and no stencil test, the depth test on. Its fragments only test and write
// depth, branch-free (the compiler vectorises the span loop). A triangle at
// most kNarrowColumns wide in the tile takes each row as one vector of
// lanes (stage5_spans.h), and a tile's bin of a chunk is drawn in one call,
// each triangle unpacked inline: the spheres' light pass draws 1M
// triangles of 2.5 fragments each, where the calls per triangle and the
// divisions that find a row's ends cost more than the depth tests.
#pragma once

#include <span>

#include "raster/stage5_coverage.h"

namespace sl::raster {

// Whether a draw is such a pass.
bool drawsDepthOnly(const DrawCall& call, const Framebuffer& fb);

// One triangle of such a draw within the tile (rasterizeTriangle: the
// traced tile).
void rasterizeDepthOnly(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile, Framebuffer& fb,
                        RasterStats& stats);

// A tile's bin of one chunk of such a draw: each triangles[entries[k]], in
// order, drawn as rasterizeDepthOnly draws it.
void rasterizeDepthOnlyBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                           std::span<const uint32_t> entries, const TileRect& tile, Framebuffer& fb,
                           RasterStats& stats);

}  // namespace sl::raster
