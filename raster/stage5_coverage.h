// Stage 5: coverage within one tile, and the fragments it makes.
//
// For each pixel of the triangle's bounds inside the tile, the three exact
// edge functions say whether the pixel centre is covered; integer stepping
// along a row is exact, so the result does not depend on where a tile starts.
// Depth and varyings are evaluated per pixel from the triangle's own
// reference point, never accumulated, for the same reason.
// Each covered pixel then goes through stage6 (per-fragment operations).
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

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

// The varyings of a triangle's three vertices, varyingCount floats each,
// where the draw's vertices or its chunk's clipped polygons keep them
// (stage3_setup.h, kClippedVertex).
struct TriangleVaryings {
  const float* vertex[3] = {nullptr, nullptr, nullptr};
};

// Visible-only shading's first pass for one triangle (below): where a
// fragment passes, `id` goes to its pixel of tileWinners, the tile's pixels
// row by row.
struct VisibilityRecord {
  int32_t* tileWinners;
  int32_t id;
};

// Hierarchical depth for shadow volumes' stencil passes: the least and
// greatest depth stored in a tile and in each of its blocks of
// kDepthBlock x kDepthBlock pixels, found when a triangle first asks and
// forgotten before a draw that may write depth. A volume triangle whose
// depths within the tile all lie on one side of that range passes (or
// fails) the depth test at every pixel, so the stencil takes one step
// everywhere without a depth per pixel. In the peer's box field 89 % of the
// volume fragments are behind everything stored in their tile. Where the
// tile's range does not decide, a row of at least 8 columns is tested
// against the blocks it crosses: that decides 45 % of zdm2's fragments left
// and 38 % of the box field's, away from where the volume crosses the
// stored surfaces (the spheres' rows are 1.2 columns on average).
// (Implemented beside the pass that uses it, stage5_wrapping_stencil.cpp.)
constexpr int kDepthBlock = 8;  // tiles are a multiple of it, so blocks align to the framebuffer

class TileDepthBounds {
 public:
  void forget() { known_ = false; }
  // False when the tile holds a NaN (which every comparison fails, so no
  // range describes how fragments fare against it).
  bool find(const Framebuffer& fb, const TileRect& tile, float& least, float& greatest);
  // The range of the blocks in the block row from pixel row y whose columns
  // hold [x0, x1], after find() has returned true for the tile.
  [[gnu::always_inline]] void findBlocks(const TileRect& tile, int y, int x0, int x1, float& least,
                                         float& greatest) const {
    const size_t row = size_t((y - tile.y0) / kDepthBlock) * size_t(blockColumns_);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int column = (x0 - tile.x0) / kDepthBlock; column <= (x1 - tile.x0) / kDepthBlock; ++column) {
      lo = std::min(lo, blockLeast_[row + size_t(column)]);
      hi = std::max(hi, blockGreatest_[row + size_t(column)]);
    }
    least = lo;
    greatest = hi;
  }

 private:
  void measure(const Framebuffer& fb, const TileRect& tile);

  bool known_ = false, ordered_ = false;
  float least_ = 0.0f, greatest_ = 0.0f;
  int blockColumns_ = 0;
  std::vector<float> blockLeast_, blockGreatest_;  // block rows of blockColumns_
};

// The fast path: exact covered spans per row, and a specialised loop per
// kind of span: depth-only, stencil-only, shadow volumes' wrapping stencil,
// and shaded with early tests. With a record, a draw that shadesVisibleOnly
// runs the tests and depth writes and records what passes, unshaded. With
// depth bounds (which the tile's owner forgets before each draw that may
// write depth), a wrapping stencil triangle tests the whole of its part of
// the tile against them first.
void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats,
                       const VisibilityRecord* record = nullptr, TileDepthBounds* depthBounds = nullptr);

// How many binned triangles ahead a tile's loop prefetches.
constexpr size_t kPrefetchAhead = 4;

// Whether a draw's fragments run a shader: it has one, and a color target
// to write or fragments it may discard.
bool runsShader(const DrawCall& call, const Framebuffer& fb);

// Visible-only shading. An opaque shaded draw (a shader that cannot
// discard, no blending, every color channel written, no stencil test) leaves
// in each pixel the color of the last of its fragments to pass the depth test
// there: later ones overwrite it. So a tile may run the tests of all such
// triangles first, recording per pixel the triangle whose fragment passed
// last, and then shade only those fragments: the same bytes as shading every
// fragment that passes, as it passes, with one shader run per pixel where
// triangles overlap. The shaders have no side effects (they only return
// colors), so the fragments left unshaded cannot be observed (GL 4.5 §14.9,
// §17.3: early tests; the invocation count is not part of the result).
bool shadesVisibleOnly(const DrawCall& call, const Framebuffer& fb);

// The first pass over a tile's bin of one chunk of such a draw: each
// triangles[entries[k]], in order, tested as rasterizeTriangle tests it with
// a record, and recorded as record.id + k.
void testVisibilityBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                       std::span<const uint32_t> entries, const TileRect& tile, Framebuffer& fb, RasterStats& stats,
                       const VisibilityRecord& record);

// The second pass for one triangle: shades its fragments at the `count`
// pixels (x[k], y[k]) it won and writes their colors.
void shadeVisible(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                  const int32_t* x, const int32_t* y, int count, Framebuffer& fb);

// The second pass for draws with a run shader: the pixels that triangles of
// one draw won, gathered across triangles into runs, so that a million
// triangles of a pixel or two each call the shader a few thousand times
// rather than a million. Each fragment is interpolated with its own
// triangle, as shadeVisible does it; the pixels of a tile's second pass are
// distinct, so shading them together gives each the bytes it gets alone
// (RunShader's contract).
class VisibleRuns {
 public:
  // Adds the `count` pixels (x[k], y[k]) that triangle t of `draw` won;
  // shades the run when it is full, and first the run of another draw.
  void add(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
           const int32_t* x, const int32_t* y, int count, Framebuffer& fb);
  // Shades the fragments gathered so far.
  void flush(Framebuffer& fb);

 private:
  static constexpr int kCapacity = kMaxTileSize;
  const DrawCall* call_ = nullptr;
  int count_ = 0;
  int32_t x_[kCapacity], y_[kCapacity];
  float depth_[kCapacity];
  bool frontFacing_[kCapacity];
  uint32_t primitiveId_[kCapacity];
  float varyings_[kMaxVaryings * kCapacity];  // varying j of fragment k at j * kCapacity + k
};

// The reference path: every pixel of the bounds tested on its own, every
// fragment through the general per-fragment code. Slower, obviously right;
// RasterConfig::referencePath selects it, and a test checks that both give
// the same bytes.
void rasterizeTriangleReference(const DrawExecution& draw, const SetupTriangle& t,
                                const TriangleVaryings& triangleVaryings, const TileRect& tile, Framebuffer& fb,
                                RasterStats& stats);

}  // namespace sl::raster
