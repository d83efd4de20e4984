// Stage 5 for shadow volumes' stencil passes: a shader-less draw whose face
// always passes the stencil test and wraps the count by constant steps on
// both depth outcomes (INCR_WRAP, DECR_WRAP or KEEP), with the depth test on.
// The triangle's rows are walked without a division per row (stage5_spans.h)
// and, with the tile's depth bounds, a triangle that passes or fails the
// depth test everywhere takes one stencil step everywhere (kept in the
// tile's sums, below, under a full write mask); another triangle's rows of
// 8 columns or more are first tested against the 8 x 8 blocks they cross.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "raster/stage5_coverage.h"

namespace sl::raster {

// A tile's stencil steps of volume triangles that pass (or fail) the depth
// test everywhere in it, kept aside as differences along each row: a step
// over the columns [first, last] adds to the difference at first and takes
// from the one after last, and apply() adds the rows' running sums to the
// stencil. Under a full write mask every wrapping op adds modulo 256 (GL 4.5
// Table 17.2), and the depth test does not read the stencil, so the sum of
// the steps is the same in any order: the same bytes as stepping each span,
// for two stores a row instead of the span's bytes. The tile's owner
// applies them before a draw that may read or otherwise write the stencil,
// and at the tile's end.
class TileStencilSums {
 public:
  explicit TileStencilSums(const TileRect& tile)
      : tile_(tile), stride_(tile.x1 - tile.x0 + 1), rowsFrom_(tile.y1), rowsTo_(tile.y0 - 1) {}

  // Rows [ya, yb] of the tile may take steps.
  void expect(int ya, int yb) {
    if (differences_.empty()) differences_.assign(size_t(stride_) * size_t(tile_.y1 - tile_.y0), 0);
    rowsFrom_ = std::min(rowsFrom_, ya);
    rowsTo_ = std::max(rowsTo_, yb);
  }

  // A step over the columns [first, last] of row y, an expected row.
  [[gnu::always_inline]] void add(int y, int first, int last, uint8_t step) {
    uint8_t* row = differences_.data() + size_t(y - tile_.y0) * size_t(stride_) - tile_.x0;
    row[first] = uint8_t(row[first] + step);
    row[last + 1] = uint8_t(row[last + 1] - step);
  }

  // Adds the kept steps to the stencil and forgets them (inline: it is called
  // before every other draw in every tile, nearly always with none kept).
  void apply(Framebuffer& fb) {
    if (rowsFrom_ <= rowsTo_) applyRows(fb);
  }

 private:
  void applyRows(Framebuffer& fb);

  TileRect tile_;
  int stride_;                        // the tile's width and one column past it
  int rowsFrom_, rowsTo_;             // the rows that may hold steps
  std::vector<uint8_t> differences_;  // the tile's rows of stride_
};

// Rasterizes the triangle within the tile and returns true when the draw's
// face for it is such a pass (the stencil and depth tests on, no shader
// run); returns false, having done nothing, otherwise.
bool rasterizeWrappingStencil(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile,
                              TileDepthBounds* depthBounds, Framebuffer& fb, RasterStats& stats);

// Whether every triangle of a draw is drawn so: both faces are such faces.
bool drawsWrappingStencil(const DrawCall& call, const Framebuffer& fb);

// Such a draw's triangles in a tile's bin of one chunk: each
// triangles[entries[k]], in order, drawn as rasterizeWrappingStencil draws it
// (the steps of whole triangles kept in `sums` when both faces' write masks
// are full; applied first when they are not).
void rasterizeWrappingStencilBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                                 std::span<const uint32_t> entries, const TileRect& tile,
                                 TileDepthBounds* depthBounds, TileStencilSums& sums, Framebuffer& fb,
                                 RasterStats& stats);

}  // namespace sl::raster
