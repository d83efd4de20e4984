// The depth-only pass (stage5_depth_only.h).
#include "raster/stage5_depth_only.h"

#include <algorithm>
#include <bit>

#include "raster/simd_dispatch.h"
#include "raster/stage5_spans.h"
#include "raster/stage6_fragment.h"

namespace sl::raster {

namespace {

// Depth-only fragments (no shader to run, no stencil): the shadow-map pass,
// in a tile narrower than a window. Branch-free, so the compiler vectorises
// it: a failed test stores back the value it read (the tile is this
// worker's alone), and the count is summed in 32 bits over a span of at
// most a tile's width.
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline uint32_t depthOnlySpan(const DrawExecution& draw, const SetupTriangle& t, int first,
                                                     int last, int y, float* depthRow) {
  const double row = rowDepth(t, y);
  uint32_t passed = 0;
  for (int x = first; x <= last; ++x) {
    const float depth = depthInRow(draw, t, row, x);
    const float stored = depthRow[x];
    const bool pass = compare<float>(Func, depth, stored);
    if constexpr (WriteDepth) depthRow[x] = pass ? depth : stored;
    passed += pass;
  }
  return passed;
}

// A narrow depth-only triangle's rows, each as one vector of
// kNarrowColumns lanes from `start` (windowStart): no loop over a
// row's one to four fragments, whose varying count the branch predictor
// kept missing.
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline void depthOnlyNarrowRows(DepthClampRange clamp, const SetupTriangle& t, int start,
                                                       int xa, int xb, int ya, int yb, Framebuffer& fb,
                                                       uint64_t& covered, uint64_t& passed) {
  LaneMask passes = {};  // minus each lane's passes: summed once per triangle, not per row
  forEachNarrowRow(t, start, xa, xb, ya, yb, [&](int y, unsigned inside) {
    passes += depthTestLanes<kNarrowColumns, Func, WriteDepth>(clamp, t, fb, start, y, laneMask(inside));
    covered += uint32_t(std::popcount(inside));
  });
  passed += setLanes(passes);
}

// A depth-only triangle's fragments in the part [xa, xb] x [ya, yb] of a
// tile, the span loop inlined into the row walk; the counts are added to
// `covered` and `passed`.
template <CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline void depthOnlyFragments(const DrawExecution& draw, const SetupTriangle& t,
                                                      const TileRect& tile, int xa, int xb, int ya, int yb,
                                                      Framebuffer& fb, uint64_t& covered, uint64_t& passed) {
  const int start = windowStart<kNarrowColumns>(xa, tile);
  const DepthClampRange clamp = depthClampOf(draw);
  if (xb - xa < kNarrowColumns && start >= 0) {
    depthOnlyNarrowRows<Func, WriteDepth>(clamp, t, start, xa, xb, ya, yb, fb, covered, passed);
    return;
  }
  if (xb - xa < kWindowColumns) {
    using Mask = WindowLanes<kWindowColumns>::Mask;
    const int from = windowStart<kWindowColumns>(xa, tile);
    Mask covers = {}, passes = {};  // minus each lane's counts, summed once per triangle
    // The mask by reference: see visibilityBin (stage5_coverage.cpp).
    auto row = [&](int y, const Mask& inside) {
      covers += inside;
      passes += depthTestLanes<kWindowColumns, Func, WriteDepth>(clamp, t, fb, from, y, inside);
    };
    if (from >= 0 && forEachWindowRow<kWindowColumns>(t, from, xa, xb, ya, yb, row)) {
      covered += setLanes(covers);
      passed += setLanes(passes);
      return;
    }
  }
  float* depth = fb.depth().data();
  if (windowStart<kWindowColumns>(xa, tile) < 0) {  // a tile narrower than a window
    forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
      covered += uint64_t(last - first + 1);
      passed += depthOnlySpan<Func, WriteDepth>(draw, t, first, last, y, depth + fb.pixelIndex(0, y));
    });
    return;
  }
  // A wider triangle's rows as windows too (forEachSpanWindow), not
  // depthOnlySpan's loop, whose last columns GCC leaves scalar. zdm2's light
  // pass: 9.7 to 8.45 ms (the box field's and the spheres' level). Windows
  // of 16 took 24.6 ms: GCC splits vectors of 16 doubles into pieces.
  using Mask = WindowLanes<kWindowColumns>::Mask;
  Mask passes = {};  // minus each lane's passes, summed once per triangle
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
    covered += uint64_t(last - first + 1);
    const double row = rowDepth(t, y);  // once a row, not once a window
    float* depthRow = depth + fb.pixelIndex(0, y);
    forEachSpanWindow<kWindowColumns>(tile, first, last, [&](int start, const Mask& inside) {
      passes += depthTestWindow<kWindowColumns, Func, WriteDepth>(clamp, t, row, depthRow, start, inside);
    });
  });
  passed += setLanes(passes);
}

// One depth-only triangle in a tile, for rasterizeTriangle (the traced tile).
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void depthOnlyTriangle(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile, int xa, int xb, int ya,
                       int yb, Framebuffer& fb, RasterStats& stats) {
  uint64_t covered = 0, passed = 0;
  depthOnlyFragments<Func, WriteDepth>(draw, t, tile, xa, xb, ya, yb, fb, covered, passed);
  stats.fragmentsCovered += covered;
  stats.fragmentsPassed += passed;
}

// A depth-only draw's bin in a tile: each triangle unpacked and drawn in one
// cloned call for the whole bin, rather than three calls per triangle (the
// spheres' light pass draws 1M triangles of 2.5 fragments each).
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void depthOnlyBin(const DrawExecution& draw, const PackedTriangle* triangles, const uint32_t* entries, size_t count,
                  const TileRect& tile, Framebuffer& fb, RasterStats& stats) {
  uint64_t covered = 0, passed = 0;
  for (size_t e = 0; e < count; ++e) {
    // The triangles of a tile are scattered through the chunk: fetch the
    // next ones while this one is drawn (measured: README, Performance).
    if (e + kPrefetchAhead < count) __builtin_prefetch(&triangles[entries[e + kPrefetchAhead]]);
    const SetupTriangle t = unpack(triangles[entries[e]], nullptr);
    const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
    const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
    depthOnlyFragments<Func, WriteDepth>(draw, t, tile, xa, xb, ya, yb, fb, covered, passed);
  }
  stats.fragmentsCovered += covered;
  stats.fragmentsPassed += passed;
}

using DepthOnlyTriangleFn = void (*)(const DrawExecution&, const SetupTriangle&, const TileRect&, int, int, int, int,
                                     Framebuffer&, RasterStats&);

template <CompareFunc Func, bool WriteDepth>
struct DepthOnlyLoop {
  static constexpr DepthOnlyTriangleFn fn = depthOnlyTriangle<Func, WriteDepth>;
};

using DepthOnlyBinFn = void (*)(const DrawExecution&, const PackedTriangle*, const uint32_t*, size_t, const TileRect&,
                               Framebuffer&, RasterStats&);

template <CompareFunc Func, bool WriteDepth>
struct DepthOnlyBinLoop {
  static constexpr DepthOnlyBinFn fn = depthOnlyBin<Func, WriteDepth>;
};

}  // namespace

bool drawsDepthOnly(const DrawCall& call, const Framebuffer& fb) {
  return !runsShader(call, fb) && !(call.state.stencil.enabled && fb.hasStencil()) && call.state.depth.testEnabled &&
         fb.hasDepth();
}

void rasterizeDepthOnly(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile, Framebuffer& fb,
                        RasterStats& stats) {
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  const DepthState& depth = draw.call->state.depth;
  spanLoopFor<DepthOnlyLoop>(depth.func, depth.writeMask)(draw, t, tile, xa, xb, ya, yb, fb, stats);
}

void rasterizeDepthOnlyBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                           std::span<const uint32_t> entries, const TileRect& tile, Framebuffer& fb,
                           RasterStats& stats) {
  const DepthState& depth = draw.call->state.depth;
  spanLoopFor<DepthOnlyBinLoop>(depth.func, depth.writeMask)(draw, triangles.data(), entries.data(), entries.size(),
                                                             tile, fb, stats);
}

}  // namespace sl::raster
