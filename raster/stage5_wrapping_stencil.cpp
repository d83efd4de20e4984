// Shadow volumes' stencil passes (stage5_wrapping_stencil.h): the stencil
// test ALWAYS passes, and both depth outcomes wrap the count by a constant
// (z-pass and z-fail, each face). stencilSpan's result (stage5_coverage.cpp)
// for a whole triangle in a tile at a time: the volumes are thin slivers
// (the peer's box field has 60 M spans a frame of 4.4 columns on average),
// so the cost is per row, not per fragment.
#include "raster/stage5_wrapping_stencil.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "raster/simd_dispatch.h"
#include "raster/stage5_spans.h"

namespace sl::raster {

namespace {

// The stencil step of an op that adds to the stored value modulo 256, or
// nullopt for the other ops: KEEP adds 0, INCR_WRAP and DECR_WRAP add and
// subtract the face's opValue (GL 4.5 Table 17.2).
std::optional<uint8_t> wrappingStep(StencilOp op, const StencilFace& face) {
  switch (op) {
    case StencilOp::Keep: return uint8_t(0);
    case StencilOp::IncrWrap: return face.opValue;
    case StencilOp::DecrWrap: return uint8_t(-int(face.opValue));
    default: return std::nullopt;
  }
}

// How fragments of a volume fare in the depth test, when they all fare alike.
enum class DepthOutcome { Mixed, AllPass, AllFail };

// How fragments whose depths lie in [lo, hi] fare against stored depths in
// [least, greatest], when that is the same for all.
template <CompareFunc Func>
[[gnu::always_inline]] inline DepthOutcome rangeOutcome(float lo, float hi, float least, float greatest) {
  bool allPass = false, allFail = false;
  switch (Func) {
    case CompareFunc::Less: allPass = hi < least, allFail = lo >= greatest; break;
    case CompareFunc::LessEqual: allPass = hi <= least, allFail = lo > greatest; break;
    case CompareFunc::Greater: allPass = lo > greatest, allFail = hi <= least; break;
    case CompareFunc::GreaterEqual: allPass = lo >= greatest, allFail = hi < least; break;
    case CompareFunc::Equal: allFail = hi < least || lo > greatest; break;
    case CompareFunc::NotEqual: allPass = hi < least || lo > greatest; break;
    case CompareFunc::Never: allFail = true; break;
    case CompareFunc::Always: allPass = true; break;
  }
  return allPass ? DepthOutcome::AllPass : allFail ? DepthOutcome::AllFail : DepthOutcome::Mixed;
}

// How all the fragments of a triangle within [xa, xb] x [ya, yb] fare in the
// depth test against stored depths in [least, greatest], when that is the
// same for all. The computed depth is monotonic in x along a row and in y
// down a column (each rounded operation of rowDepth and depthInRow is), in
// the same direction in every row, so over the rectangle its extremes are
// at the four corners: exactly the fragments' values there. The plane's
// terms must be finite for that: an infinite slope times a zero offset
// would be NaN inside.
template <CompareFunc Func>
[[gnu::always_inline]] inline DepthOutcome depthOutcome(const DrawExecution& draw, const SetupTriangle& t, int xa,
                                                       int xb, int ya, int yb, float least, float greatest) {
  if constexpr (Func == CompareFunc::Never) return DepthOutcome::AllFail;
  if constexpr (Func == CompareFunc::Always) return DepthOutcome::AllPass;
  const double rows[2] = {rowDepth(t, ya), rowDepth(t, yb)};
  const double columns[2] = {t.dDepthDx * ((xa + double(kPixelCenterOffset)) - t.x0),
                             t.dDepthDx * ((xb + double(kPixelCenterOffset)) - t.x0)};
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  bool finite = true;
  for (const double row : rows) {
    for (const double column : columns) {
      const double plane = row + column;  // depthInRow's sum, as it computes it
      finite = finite && std::isfinite(row) && std::isfinite(column) && std::isfinite(plane);
      const float depth = clampDepth(draw, plane);
      lo = std::min(lo, depth);
      hi = std::max(hi, depth);
    }
  }
  if (!finite) return DepthOutcome::Mixed;
  return rangeOutcome<Func>(lo, hi, least, greatest);
}

// How the fragments [first, last] of a row fare against stored depths in
// [least, greatest], when that is the same for all: the computed depth is
// monotonic along the row, so its extremes are the two ends' (as above).
template <CompareFunc Func>
[[gnu::always_inline]] inline DepthOutcome rowOutcome(const DrawExecution& draw, const SetupTriangle& t, double row,
                                                     int first, int last, float least, float greatest) {
  const double planeFirst = row + t.dDepthDx * ((first + double(kPixelCenterOffset)) - t.x0);
  const double planeLast = row + t.dDepthDx * ((last + double(kPixelCenterOffset)) - t.x0);
  if (!std::isfinite(row) || !std::isfinite(planeFirst) || !std::isfinite(planeLast)) return DepthOutcome::Mixed;
  const float depthFirst = clampDepth(draw, planeFirst), depthLast = clampDepth(draw, planeLast);
  return rangeOutcome<Func>(std::min(depthFirst, depthLast), std::max(depthFirst, depthLast), least, greatest);
}

// A stored value wrapped by a step under the write mask (GL 4.5 §17.3.5:
// the mask selects the bits the op writes).
[[gnu::always_inline]] inline uint8_t wrapped(uint8_t stored, uint8_t step, uint8_t writeMask) {
  return uint8_t((stored & ~writeMask) | (uint8_t(stored + step) & writeMask));
}

// One step of the stencil at the columns [first, last] of a row, at most
// kStencilWindow of them, as one vector of kStencilWindow bytes within the
// tile (which ends at column tileX1 and is this worker's, so the bytes
// around the span are read and stored back unchanged): no loop, whose exit
// after a varying few columns the branch predictor keeps missing (it took
// the peer's box-field stencil pass from 981 to 757 ms). Returns how many
// values changed.
constexpr int kStencilWindow = 16;
[[gnu::always_inline]] inline uint64_t stepStencilWindow(uint8_t* stencilRow, int first, int last, int tileX1,
                                                         uint8_t step, uint8_t writeMask) {
  using Bytes = uint8_t __attribute__((vector_size(kStencilWindow)));
  using Lanes = int8_t __attribute__((vector_size(kStencilWindow)));
  const int start = std::min(first, tileX1 - kStencilWindow);
  const Lanes lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  const Lanes inSpan = (lane >= int8_t(first - start)) & (lane <= int8_t(last - start));
  Bytes stored;
  std::memcpy(&stored, stencilRow + start, sizeof stored);
  const Bytes updated = (stored & uint8_t(~writeMask)) | ((stored + step) & writeMask);
  const Bytes result = stored ^ ((updated ^ stored) & reinterpret_cast<Bytes>(inSpan));
  std::memcpy(stencilRow + start, &result, sizeof result);
  // Each changed byte is eight set bits of the mask.
  const Lanes changed = result != stored;
  uint64_t halves[2];
  std::memcpy(halves, &changed, sizeof halves);
  return uint64_t(__builtin_popcountll(halves[0]) + __builtin_popcountll(halves[1])) / 8;
}

// One step at the columns [first, last] of a row of a tile; returns how many
// values changed.
[[gnu::always_inline]] inline uint64_t stepStencilRow(uint8_t* stencilRow, int first, int last, const TileRect& tile,
                                                      uint8_t step, uint8_t writeMask) {
  uint64_t writes = 0;
  if (tile.x1 - tile.x0 >= kStencilWindow) {
    // Whole windows from the first column, then one for the rest, which
    // leaves the columns before it as they are.
    int x = first;
    for (; last - x >= kStencilWindow; x += kStencilWindow)
      writes += stepStencilWindow(stencilRow, x, x + kStencilWindow - 1, tile.x1, step, writeMask);
    return writes + stepStencilWindow(stencilRow, x, last, tile.x1, step, writeMask);
  }
  for (int x = first; x <= last; ++x) {
    const uint8_t stored = stencilRow[x];
    const uint8_t updated = wrapped(stored, step, writeMask);
    writes += updated != stored;
    stencilRow[x] = updated;
  }
  return writes;
}

// A triangle whose fragments in the tile all pass (or all fail) the depth
// test: one step everywhere. A step of zero (z-fail's KEEP on a pass) is not
// even stored. (Only zero: a step with no bit under the write mask can still
// carry into one, 0x8F + 1 under 0xF0.)
SL_SIMD_CLONES
[[gnu::noinline]] void stepStencilTriangle(const SetupTriangle& t, const TileRect& tile, int xa, int xb, int ya,
                                           int yb, uint8_t step, uint8_t writeMask, Framebuffer& fb,
                                           uint64_t& covered, uint64_t& writes) {
  uint64_t coveredHere = 0, writesHere = 0;
  const bool changes = step != 0;
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
    coveredHere += uint64_t(last - first + 1);
    if (changes) writesHere += stepStencilRow(fb.stencil().data() + fb.pixelIndex(0, y), first, last, tile, step,
                                              writeMask);
  });
  covered = coveredHere;
  writes = writesHere;
}

// The fragments [first, last] of row y, each tested against its stored
// depth; returns how many pass, and adds the values changed to `writes`.
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline uint64_t testStencilRow(const DrawExecution& draw, const SetupTriangle& t,
                                                      double row, int y, int first, int last, uint8_t passStep,
                                                      uint8_t failStep, uint8_t writeMask, Framebuffer& fb,
                                                      uint64_t& writes) {
  const size_t rowStart = fb.pixelIndex(0, y);
  uint8_t* stencilRow = fb.stencil().data() + rowStart;
  float* depthRow = fb.depth().data() + rowStart;
  uint64_t passed = 0;
  if (writeMask == 0xFF) {
    // Under a full mask the op adds, and changes the value unless its step
    // is zero.
    for (int x = first; x <= last; ++x) {
      const float depth = depthInRow(draw, t, row, x);
      const float storedDepth = depthRow[x];
      const bool pass = compare<float>(Func, depth, storedDepth);
      const uint8_t step = uint8_t(failStep ^ ((passStep ^ failStep) & -uint8_t(pass)));
      writes += step != 0;
      stencilRow[x] = uint8_t(stencilRow[x] + step);
      if constexpr (WriteDepth) depthRow[x] = pass ? depth : storedDepth;
      passed += pass;
    }
    return passed;
  }
  for (int x = first; x <= last; ++x) {
    const float depth = depthInRow(draw, t, row, x);
    const float storedDepth = depthRow[x];
    const bool pass = compare<float>(Func, depth, storedDepth);
    const uint8_t stored = stencilRow[x];
    // The step chosen by a mask, not a branch: passes and fails mix
    // along a row where a volume crosses the stored depths.
    const uint8_t step = uint8_t(failStep ^ ((passStep ^ failStep) & -uint8_t(pass)));
    const uint8_t updated = wrapped(stored, step, writeMask);
    writes += updated != stored;
    stencilRow[x] = updated;
    if constexpr (WriteDepth) depthRow[x] = pass ? depth : storedDepth;
    passed += pass;
  }
  return passed;
}

// A row of at least this many columns is first decided against the blocks it
// crosses: below it, testing each fragment costs about as much as the
// decision (zdm2's and the spheres' stencil passes with 2, 4 and 8).
constexpr int kDecidedRowColumns = 8;

// stepStencilTriangle's steps kept in the tile's sums, under a full write
// mask: every covered value changes unless the step is zero.
SL_SIMD_CLONES
[[gnu::noinline]] void sumStencilTriangle(const SetupTriangle& t, int xa, int xb, int ya, int yb, uint8_t step,
                                          TileStencilSums& sums, uint64_t& covered) {
  uint64_t coveredHere = 0;
  if (step == 0) {
    forEachSpan(t, xa, xb, ya, yb, [&](int, int first, int last) { coveredHere += uint64_t(last - first + 1); });
  } else {
    sums.expect(ya, yb);
    forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
      coveredHere += uint64_t(last - first + 1);
      sums.add(y, first, last, step);
    });
  }
  covered = coveredHere;
}

// A whole triangle in a tile, exactly as applyStencilOp computes it, the
// counters in registers across rows. With depth bounds (no depth writes),
// a triangle whose fragments all pass or all fail takes one step everywhere,
// without a depth per pixel (kept in `sums` when there are, which needs a
// full write mask).
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline void wrappingStencilFragments(const DrawExecution& draw, const SetupTriangle& t,
                                                            const TileRect& tile, TileDepthBounds* depthBounds,
                                                            TileStencilSums* sums, uint8_t passStep,
                                                            uint8_t failStep, uint8_t writeMask, Framebuffer& fb,
                                                            RasterStats& stats) {
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  float least = 0.0f, greatest = 0.0f;
  const bool bounded = !WriteDepth && depthBounds && depthBounds->find(fb, tile, least, greatest);
  if (bounded) {
    const DepthOutcome outcome = depthOutcome<Func>(draw, t, xa, xb, ya, yb, least, greatest);
    if (outcome != DepthOutcome::Mixed) {
      const bool passes = outcome == DepthOutcome::AllPass;
      const uint8_t step = passes ? passStep : failStep;
      uint64_t covered = 0, writes = 0;
      if (sums) {
        sumStencilTriangle(t, xa, xb, ya, yb, step, *sums, covered);
        writes = step != 0 ? covered : 0;
      } else {
        stepStencilTriangle(t, tile, xa, xb, ya, yb, step, writeMask, fb, covered, writes);
      }
      stats.fragmentsCovered += covered;
      stats.fragmentsPassed += passes ? covered : 0;
      stats.stencilWrites += writes;
      return;
    }
  }
  if (bounded && sums) sums->expect(ya, yb);
  uint64_t covered = 0, passed = 0, writes = 0;
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) __attribute__((always_inline)) {
    const int columns = last - first + 1;
    const auto count = uint64_t(columns);
    covered += count;
    const double row = rowDepth(t, y);
    if (bounded && columns >= kDecidedRowColumns) {
      // The row against the blocks it crosses: decided where the volume is
      // far from the stored surfaces that made the tile's range wide.
      float blocksLeast = 0.0f, blocksGreatest = 0.0f;
      depthBounds->findBlocks(tile, y, first, last, blocksLeast, blocksGreatest);
      const DepthOutcome fares = rowOutcome<Func>(draw, t, row, first, last, blocksLeast, blocksGreatest);
      if (fares != DepthOutcome::Mixed) {
        const bool passes = fares == DepthOutcome::AllPass;
        const uint8_t step = passes ? passStep : failStep;
        passed += passes ? count : 0;
        if (sums) {
          if (step != 0) sums->add(y, first, last, step);
          writes += step != 0 ? count : 0;
        } else if (step != 0) {
          writes += stepStencilRow(fb.stencil().data() + fb.pixelIndex(0, y), first, last, tile, step, writeMask);
        }
        return;
      }
    }
    passed += testStencilRow<Func, WriteDepth>(draw, t, row, y, first, last, passStep, failStep, writeMask, fb,
                                               writes);
  });
  stats.fragmentsCovered += covered;
  stats.fragmentsPassed += passed;
  stats.stencilWrites += writes;
}

// One triangle, for rasterizeTriangle.
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void wrappingStencilTriangle(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile,
                             TileDepthBounds* depthBounds, uint8_t passStep, uint8_t failStep, uint8_t writeMask,
                             Framebuffer& fb, RasterStats& stats) {
  wrappingStencilFragments<Func, WriteDepth>(draw, t, tile, depthBounds, nullptr, passStep, failStep, writeMask, fb,
                                             stats);
}

// A face's steps on a depth pass and fail, and its write mask.
struct WrappingFace {
  uint8_t passStep, failStep, writeMask;
};

// The face's steps, or nullopt when it is not a wrapping face.
std::optional<WrappingFace> wrappingFace(const StencilFace& face) {
  const std::optional<uint8_t> onPass = wrappingStep(face.depthPass, face), onFail = wrappingStep(face.depthFail, face);
  if (face.func != CompareFunc::Always || !onPass || !onFail) return std::nullopt;
  return WrappingFace{*onPass, *onFail, face.writeMask};
}

// A tile's bin of one chunk of a draw whose faces both wrap: each triangle
// unpacked and drawn in one cloned call for the whole bin, as depthOnlyBin
// does it (the spheres' volumes are 1.2M triangle visits of tiles a frame).
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void wrappingStencilBin(const DrawExecution& draw, const PackedTriangle* triangles, const uint32_t* entries,
                        size_t count, const TileRect& tile, TileDepthBounds* depthBounds, TileStencilSums* sums,
                        const WrappingFace& front, const WrappingFace& back, Framebuffer& fb, RasterStats& stats) {
  for (size_t e = 0; e < count; ++e) {
    if (e + kPrefetchAhead < count) __builtin_prefetch(&triangles[entries[e + kPrefetchAhead]]);
    const SetupTriangle t = unpack(triangles[entries[e]], nullptr);
    const WrappingFace& face = t.frontFacing ? front : back;
    wrappingStencilFragments<Func, WriteDepth>(draw, t, tile, depthBounds, sums, face.passStep, face.failStep,
                                               face.writeMask, fb, stats);
  }
}

using WrappingStencilTriangleFn = void (*)(const DrawExecution&, const SetupTriangle&, const TileRect&,
                                           TileDepthBounds*, uint8_t, uint8_t, uint8_t, Framebuffer&, RasterStats&);

template <CompareFunc Func, bool WriteDepth>
struct WrappingStencilLoop {
  static constexpr WrappingStencilTriangleFn fn = wrappingStencilTriangle<Func, WriteDepth>;
};

using WrappingStencilBinFn = void (*)(const DrawExecution&, const PackedTriangle*, const uint32_t*, size_t,
                                      const TileRect&, TileDepthBounds*, TileStencilSums*, const WrappingFace&,
                                      const WrappingFace&, Framebuffer&, RasterStats&);

template <CompareFunc Func, bool WriteDepth>
struct WrappingStencilBinLoop {
  static constexpr WrappingStencilBinFn fn = wrappingStencilBin<Func, WriteDepth>;
};

}  // namespace

bool rasterizeWrappingStencil(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile,
                              TileDepthBounds* depthBounds, Framebuffer& fb, RasterStats& stats) {
  const DrawCall& call = *draw.call;
  const std::optional<WrappingFace> face =
      wrappingFace(t.frontFacing ? call.state.stencil.front : call.state.stencil.back);
  if (!face) return false;
  const WrappingStencilTriangleFn wrapping =
      spanLoopFor<WrappingStencilLoop>(call.state.depth.func, call.state.depth.writeMask);
  wrapping(draw, t, tile, depthBounds, face->passStep, face->failStep, face->writeMask, fb, stats);
  return true;
}

bool drawsWrappingStencil(const DrawCall& call, const Framebuffer& fb) {
  return !runsShader(call, fb) && call.state.stencil.enabled && fb.hasStencil() && call.state.depth.testEnabled &&
         fb.hasDepth() && wrappingFace(call.state.stencil.front) && wrappingFace(call.state.stencil.back);
}

void rasterizeWrappingStencilBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                                 std::span<const uint32_t> entries, const TileRect& tile,
                                 TileDepthBounds* depthBounds, TileStencilSums& sums, Framebuffer& fb,
                                 RasterStats& stats) {
  const DrawCall& call = *draw.call;
  const std::optional<WrappingFace> front = wrappingFace(call.state.stencil.front);
  const std::optional<WrappingFace> back = wrappingFace(call.state.stencil.back);
  const bool summed = front->writeMask == 0xFF && back->writeMask == 0xFF;
  if (!summed) sums.apply(fb);
  const WrappingStencilBinFn wrapping =
      spanLoopFor<WrappingStencilBinLoop>(call.state.depth.func, call.state.depth.writeMask);
  wrapping(draw, triangles.data(), entries.data(), entries.size(), tile, depthBounds, summed ? &sums : nullptr,
           front.value(), back.value(), fb, stats);
}

void TileStencilSums::applyRows(Framebuffer& fb) {
  for (int y = rowsFrom_; y <= rowsTo_; ++y) {
    uint8_t* differences = differences_.data() + size_t(y - tile_.y0) * size_t(stride_);
    uint8_t* stencilRow = fb.stencil().data() + fb.pixelIndex(tile_.x0, y);
    uint8_t sum = 0;
    for (int x = 0; x < stride_ - 1; ++x) {
      sum = uint8_t(sum + differences[x]);
      stencilRow[x] = uint8_t(stencilRow[x] + sum);
    }
    std::fill_n(differences, stride_, uint8_t(0));
  }
  rowsFrom_ = tile_.y1;
  rowsTo_ = tile_.y0 - 1;
}

bool TileDepthBounds::find(const Framebuffer& fb, const TileRect& tile, float& least, float& greatest) {
  if (!known_) measure(fb, tile);
  least = least_;
  greatest = greatest_;
  return ordered_;
}

void TileDepthBounds::measure(const Framebuffer& fb, const TileRect& tile) {
  const int width = tile.x1 - tile.x0;
  blockColumns_ = (width + kDepthBlock - 1) / kDepthBlock;
  const int blockRows = (tile.y1 - tile.y0 + kDepthBlock - 1) / kDepthBlock;
  blockLeast_.resize(size_t(blockColumns_) * size_t(blockRows));
  blockGreatest_.resize(blockLeast_.size());
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  bool ordered = true;
  // Each column's range over a block row first, in loops GCC vectorises,
  // then each block's over its columns.
  float columnLeast[kMaxTileSize], columnGreatest[kMaxTileSize];
  size_t block = 0;
  for (int blockY = tile.y0; blockY < tile.y1; blockY += kDepthBlock) {
    std::fill_n(columnLeast, width, kInfinity);
    std::fill_n(columnGreatest, width, -kInfinity);
    for (int y = blockY; y < std::min(tile.y1, blockY + kDepthBlock); ++y) {
      const float* depthRow = fb.depth().data() + fb.pixelIndex(tile.x0, y);
      bool rowOrdered = true;
      for (int x = 0; x < width; ++x) {
        const float depth = depthRow[x];
        rowOrdered &= depth == depth;
        columnLeast[x] = std::min(columnLeast[x], depth);
        columnGreatest[x] = std::max(columnGreatest[x], depth);
      }
      ordered = ordered && rowOrdered;
    }
    for (int x0 = 0; x0 < width; x0 += kDepthBlock, ++block) {
      float lo = kInfinity, hi = -kInfinity;
      for (int x = x0; x < std::min(width, x0 + kDepthBlock); ++x) {
        lo = std::min(lo, columnLeast[x]);
        hi = std::max(hi, columnGreatest[x]);
      }
      blockLeast_[block] = lo;
      blockGreatest_[block] = hi;
    }
  }
  known_ = true;
  ordered_ = ordered;
  least_ = *std::min_element(blockLeast_.begin(), blockLeast_.end());
  greatest_ = *std::max_element(blockGreatest_.begin(), blockGreatest_.end());
}

}  // namespace sl::raster
