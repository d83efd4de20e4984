// Stage 1: vertex processing. Every vertex of a draw is shaded exactly once,
// into a post-transform buffer indexed like the draw's vertices, so indexed
// meshes pay one shader call per vertex, not per triangle corner.
#pragma once

#include <cstdint>
#include <span>

#include "raster/rasterizer.h"

namespace sl::raster {

// Shades vertices [begin, end) of `call` into out[begin, end).
void shadeVertices(const DrawCall& call, uint32_t begin, uint32_t end, std::span<VertexOut> out);

}  // namespace sl::raster
