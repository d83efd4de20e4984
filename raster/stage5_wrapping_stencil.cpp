// Shadow volumes' stencil passes (stage5_wrapping_stencil.h): the stencil
// test ALWAYS passes, and both depth outcomes wrap the count by a constant
// (z-pass and z-fail, each face). stencilSpan's result (stage5_coverage.cpp)
// for a whole triangle in a tile at a time: the volumes are thin slivers
// (the peer's box field has 60 M spans a frame of 4.4 columns on average),
// so the cost is per row, not per fragment.
#include "raster/stage5_wrapping_stencil.h"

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

// How all the fragments of a triangle within [xa, xb] x [ya, yb] fare in the
// depth test against stored depths in [least, greatest], when that is the
// same for all. The computed depth is monotonic in x along a row and in y
// down a column (each rounded operation of rowDepth and depthInRow is), in
// the same direction in every row, so over the rectangle its extremes are
// at the four corners: exactly the fragments' values there. The plane's
// terms must be finite for that: an infinite slope times a zero offset
// would be NaN inside.
enum class DepthOutcome { Mixed, AllPass, AllFail };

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
  bool allPass = false, allFail = false;
  switch (Func) {
    case CompareFunc::Less: allPass = hi < least, allFail = lo >= greatest; break;
    case CompareFunc::LessEqual: allPass = hi <= least, allFail = lo > greatest; break;
    case CompareFunc::Greater: allPass = lo > greatest, allFail = hi <= least; break;
    case CompareFunc::GreaterEqual: allPass = lo >= greatest, allFail = hi < least; break;
    case CompareFunc::Equal: allFail = hi < least || lo > greatest; break;
    case CompareFunc::NotEqual: allPass = hi < least || lo > greatest; break;
    default: break;
  }
  return allPass ? DepthOutcome::AllPass : allFail ? DepthOutcome::AllFail : DepthOutcome::Mixed;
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
    if (!changes) return;
    uint8_t* stencilRow = fb.stencil().data() + fb.pixelIndex(0, y);
    if (tile.x1 - tile.x0 >= kStencilWindow) {
      // Whole windows from the first column, then one for the rest, which
      // leaves the columns before it as they are.
      int x = first;
      for (; last - x >= kStencilWindow; x += kStencilWindow)
        writesHere += stepStencilWindow(stencilRow, x, x + kStencilWindow - 1, tile.x1, step, writeMask);
      writesHere += stepStencilWindow(stencilRow, x, last, tile.x1, step, writeMask);
      return;
    }
    for (int x = first; x <= last; ++x) {
      const uint8_t stored = stencilRow[x];
      const uint8_t updated = wrapped(stored, step, writeMask);
      writesHere += updated != stored;
      stencilRow[x] = updated;
    }
  });
  covered = coveredHere;
  writes = writesHere;
}

// A whole triangle in a tile, exactly as applyStencilOp computes it, the
// counters in registers across rows. With depth bounds (no depth writes),
// a triangle whose fragments all pass or all fail takes one step everywhere,
// without a depth per pixel.
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline void wrappingStencilFragments(const DrawExecution& draw, const SetupTriangle& t,
                                                            const TileRect& tile, TileDepthBounds* depthBounds,
                                                            uint8_t passStep, uint8_t failStep, uint8_t writeMask,
                                                            Framebuffer& fb, RasterStats& stats) {
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  float least = 0.0f, greatest = 0.0f;
  if (!WriteDepth && depthBounds && depthBounds->find(fb, tile, least, greatest)) {
    const DepthOutcome outcome = depthOutcome<Func>(draw, t, xa, xb, ya, yb, least, greatest);
    if (outcome != DepthOutcome::Mixed) {
      const bool passes = outcome == DepthOutcome::AllPass;
      uint64_t covered = 0, writes = 0;
      stepStencilTriangle(t, tile, xa, xb, ya, yb, passes ? passStep : failStep, writeMask, fb, covered, writes);
      stats.fragmentsCovered += covered;
      stats.fragmentsPassed += passes ? covered : 0;
      stats.stencilWrites += writes;
      return;
    }
  }
  uint64_t covered = 0, passed = 0, writes = 0;
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
    covered += uint64_t(last - first + 1);
    const size_t rowStart = fb.pixelIndex(0, y);
    uint8_t* stencilRow = fb.stencil().data() + rowStart;
    float* depthRow = fb.depth().data() + rowStart;
    const double row = rowDepth(t, y);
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
  wrappingStencilFragments<Func, WriteDepth>(draw, t, tile, depthBounds, passStep, failStep, writeMask, fb, stats);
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
                        size_t count, const TileRect& tile, TileDepthBounds* depthBounds, const WrappingFace& front,
                        const WrappingFace& back, Framebuffer& fb, RasterStats& stats) {
  for (size_t e = 0; e < count; ++e) {
    if (e + kPrefetchAhead < count) __builtin_prefetch(&triangles[entries[e + kPrefetchAhead]]);
    const SetupTriangle t = unpack(triangles[entries[e]], nullptr);
    const WrappingFace& face = t.frontFacing ? front : back;
    wrappingStencilFragments<Func, WriteDepth>(draw, t, tile, depthBounds, face.passStep, face.failStep,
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
                                      const TileRect&, TileDepthBounds*, const WrappingFace&, const WrappingFace&,
                                      Framebuffer&, RasterStats&);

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
                                 TileDepthBounds* depthBounds, Framebuffer& fb, RasterStats& stats) {
  const DrawCall& call = *draw.call;
  const std::optional<WrappingFace> front = wrappingFace(call.state.stencil.front);
  const std::optional<WrappingFace> back = wrappingFace(call.state.stencil.back);
  const WrappingStencilBinFn wrapping =
      spanLoopFor<WrappingStencilBinLoop>(call.state.depth.func, call.state.depth.writeMask);
  wrapping(draw, triangles.data(), entries.data(), entries.size(), tile, depthBounds, front.value(), back.value(), fb,
           stats);
}

bool TileDepthBounds::find(const Framebuffer& fb, const TileRect& tile, float& least, float& greatest) {
  if (!known_) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    bool ordered = true;
    for (int y = tile.y0; y < tile.y1; ++y) {
      const float* depthRow = fb.depth().data() + fb.pixelIndex(0, y);
      for (int x = tile.x0; x < tile.x1; ++x) {
        const float depth = depthRow[x];
        ordered = ordered && depth == depth;
        lo = std::min(lo, depth);
        hi = std::max(hi, depth);
      }
    }
    known_ = true;
    ordered_ = ordered;
    least_ = lo;
    greatest_ = hi;
  }
  least = least_;
  greatest = greatest_;
  return ordered_;
}

}  // namespace sl::raster
