// Stage 5's shared pieces, for its span loops (stage5_coverage.cpp) and the
// shadow volumes' stencil pass (stage5_wrapping_stencil.cpp): the depth
// plane at a row and a pixel, and the covered spans of a triangle's rows
// within a tile.
//
// Every helper is always_inline: GCC does not inline a function built for
// the baseline into an SL_SIMD_CLONES clone by itself, and the calls cost
// the shadow volumes' pass a fifth of its time.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "raster/stage5_coverage.h"
#include "raster/stage6_fragment.h"

namespace sl::raster {

// The depth plane at a row, then at a pixel of that row (clamped). Every
// span loop of stage 5 evaluates exactly these two, so they agree bit for
// bit, and none depends on where a tile starts.
[[gnu::always_inline]] inline double rowDepth(const SetupTriangle& t, int y) {
  return t.depthAtV0 + t.dDepthDy * ((y + double(kPixelCenterOffset)) - t.y0);
}

[[gnu::always_inline]] inline float clampDepth(const DrawExecution& draw, double planeDepth) {
  // Depth clamp clamps to the depth range (GL 4.5 §13.7); without it the
  // range is (-inf, inf), which changes no value, NaN included. The depth
  // buffer is DEPTH_COMPONENT32F as ARB_depth_buffer_float defines it (values
  // in [0, 1], unlike NV_depth_buffer_float's unclamped range), so the offset
  // depth is clamped to [0, 1] before the test and the write.
  const float depth = std::clamp(float(planeDepth), draw.depthClampMin, draw.depthClampMax);
  return std::clamp(depth, 0.0f, 1.0f);
}

[[gnu::always_inline]] inline float depthInRow(const DrawExecution& draw, const SetupTriangle& t, double row, int x) {
  return clampDepth(draw, row + t.dDepthDx * ((x + double(kPixelCenterOffset)) - t.x0));
}

// ceil(a / b) and floor(a / b) for b > 0.
[[gnu::always_inline]] inline int64_t ceilDiv(int64_t a, int64_t b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); }
[[gnu::always_inline]] inline int64_t floorDivPositive(int64_t a, int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// Biased edge function i at pixel (x, y): the centre is inside edge i when
// it is >= 0.
[[gnu::always_inline]] inline int64_t biasedEdge(const SetupTriangle& t, int i, int x, int y) {
  return t.stepX[i] * x + t.stepY[i] * y + t.offset[i] - t.bias[i];
}

// floor(a / d) and a's remainder a - floor(a / d) * d in [0, d), for d > 0.
[[gnu::always_inline]] inline void floorDivMod(int64_t a, int64_t d, int64_t& quotient, int64_t& remainder) {
  quotient = a / d;
  remainder = a % d;
  const bool below = remainder < 0;  // truncation rounded a negative a up
  quotient -= below;
  remainder += below ? d : 0;
}

// A triangle at most this many columns wide in a tile has its rows found
// pixel by pixel: each column's centre tested against the three edges (the
// sign of the three values ORed is the pixel's), which costs less than the
// divisions that find a wider row's ends. The spheres' light pass draws 1M
// triangles of 2.5 fragments each: 80 against 91 ms; 8 columns were slower
// than 4 (88 ms).
constexpr int kNarrowColumns = 4;
static_assert(kNarrowColumns == 4, "the lane constants below list four lanes");

// Calls row(y, inside) for each row of [ya, yb] of a triangle at most
// kNarrowColumns wide within [xa, xb], where bit k of `inside` says whether
// the triangle covers the centre of column start + k, for a window of
// columns [start, start + kNarrowColumns) that holds [xa, xb].
template <class Row>
[[gnu::always_inline]] inline void forEachNarrowRow(const SetupTriangle& t, int start, int xa, int xb, int ya, int yb,
                                                    Row&& row) {
  // Each edge's values at the window's columns, one lane a column.
  using EdgeLanes = int64_t __attribute__((vector_size(8 * kNarrowColumns)));
  using SignLanes = uint64_t __attribute__((vector_size(8 * kNarrowColumns)));
  const EdgeLanes lanes = {0, 1, 2, 3};
  EdgeLanes edge[3];
  for (int i = 0; i < 3; ++i) edge[i] = biasedEdge(t, i, start, ya) + t.stepX[i] * lanes;
  const unsigned columns = ((1u << (xb - xa + 1)) - 1) << (xa - start);
  for (int y = ya; y <= yb; ++y) {
    // A centre is inside when no edge value is negative: the ORed values'
    // sign bits, lane k to bit k.
    const SignLanes outside = SignLanes(edge[0] | edge[1] | edge[2]) >> 63;
    const unsigned inside = ~unsigned(outside[0] | outside[1] << 1 | outside[2] << 2 | outside[3] << 3);
    row(y, inside & columns);
    for (int i = 0; i < 3; ++i) edge[i] += t.stepY[i];
  }
}

// The same rows as spans. A triangle's covered centres in a row are
// contiguous (it is convex), so the row's mask gives its span.
template <class Span>
[[gnu::always_inline]] inline void forEachNarrowSpan(const SetupTriangle& t, int xa, int xb, int ya, int yb,
                                                     Span&& span) {
  forEachNarrowRow(t, xa, xa, xb, ya, yb, [&](int y, unsigned inside) {
    if (inside) span(y, xa + std::countr_zero(inside), xa + (31 - std::countl_zero(inside)));
  });
}

// The window of N columns that a narrow or small triangle's rows are tested
// in as vectors: from xa, or nearer the tile's left edge where the tile ends
// first, so that it stays within the tile (whose pixels are this worker's
// alone). -1 when the tile is narrower than the window (the last column of
// tiles of a framebuffer may be).
template <int N>
[[gnu::always_inline]] inline int windowStart(int xa, const TileRect& tile) {
  if (tile.x1 - tile.x0 < N) return -1;
  return std::min(xa, tile.x1 - N);
}

// Vectors over a window of N columns from a column `start`, column
// start + k in lane k. Written out for each N: GCC ignores vector_size in a
// template's dependent type.
template <int N>
struct WindowLanes;
#define SL_WINDOW_LANES(N)                                                         \
  template <>                                                                      \
  struct WindowLanes<N> {                                                          \
    using Mask = int32_t __attribute__((vector_size(4 * (N))));                    \
    using Depths = float __attribute__((vector_size(4 * (N))));                    \
    using Doubles = double __attribute__((vector_size(8 * (N))));                  \
    using Edges = uint32_t __attribute__((vector_size(4 * (N)))); /* mod 2^32 */ \
  }
SL_WINDOW_LANES(4);
SL_WINDOW_LANES(8);
#undef SL_WINDOW_LANES

// A narrow row's lane mask.
using LaneMask = WindowLanes<kNarrowColumns>::Mask;

// Lane k all ones where bit k of `bits` is set.
[[gnu::always_inline]] inline LaneMask laneMask(unsigned bits) {
  const LaneMask bit = {1, 2, 4, 8};
  return ((LaneMask{} + int32_t(bits)) & bit) != 0;
}

// How many lanes of a mask are set; of a sum of masks, how many lanes were
// set in all of them together.
template <class Mask>
[[gnu::always_inline]] inline uint32_t setLanes(Mask mask) {
  int32_t sum = 0;
  for (size_t k = 0; k < sizeof mask / sizeof sum; ++k) sum += mask[k];
  return uint32_t(-sum);
}

// std::clamp lane by lane: lo where v < lo, else hi where hi < v, else v.
template <class Depths>
[[gnu::always_inline]] inline Depths clampLanes(Depths v, Depths lo, Depths hi) {
  const Depths belowHi = hi < v ? hi : v;
  return v < lo ? lo : belowHi;
}

// A draw's depth clamp range as values, which a loop keeps in registers:
// for all the compiler knows a depth store may change the draw's fields, so
// it loads them again after every store.
struct DepthClampRange {
  float min, max;
};
[[gnu::always_inline]] inline DepthClampRange depthClampOf(const DrawExecution& draw) {
  return {draw.depthClampMin, draw.depthClampMax};
}

// depthInRow at the columns start + k, lane by lane the same IEEE operations
// in the same order (clampDepth's clamps as selects that keep a NaN, as
// std::clamp does).
template <int N>
[[gnu::always_inline]] inline typename WindowLanes<N>::Depths depthsInRow(DepthClampRange clamp, const SetupTriangle& t,
                                                                          double row, int start) {
  using Depths = typename WindowLanes<N>::Depths;
  typename WindowLanes<N>::Doubles columns;
  for (int k = 0; k < N; ++k) columns[k] = double(start) + double(k);  // exact
  const auto plane = row + t.dDepthDx * ((columns + double(kPixelCenterOffset)) - t.x0);
  const Depths depth = __builtin_convertvector(plane, Depths);
  const Depths clamped = clampLanes(depth, Depths{} + clamp.min, Depths{} + clamp.max);
  return clampLanes(clamped, Depths{}, Depths{} + 1.0f);
}

// compare() lane by lane.
template <CompareFunc Func, class Depths>
[[gnu::always_inline]] inline auto compareLanes(Depths incoming, Depths stored) {
  using Mask = decltype(incoming < stored);
  switch (Func) {
    case CompareFunc::Never: return Mask{};
    case CompareFunc::Less: return incoming < stored;
    case CompareFunc::Equal: return incoming == stored;
    case CompareFunc::LessEqual: return incoming <= stored;
    case CompareFunc::Greater: return incoming > stored;
    case CompareFunc::NotEqual: return incoming != stored;
    case CompareFunc::GreaterEqual: return incoming >= stored;
    case CompareFunc::Always: break;
  }
  return Mask{} - 1;
}

// The depth test of one row of a window of N columns from `start`, its
// covered columns the lanes of `inside`, given the row's depth plane value
// (rowDepth) and its stored depths. Returns the covered lanes that pass;
// with WriteDepth their depths are written, and the other lanes store back
// what they read (the window lies in the worker's tile).
template <int N, CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline typename WindowLanes<N>::Mask depthTestWindow(DepthClampRange clamp,
                                                                            const SetupTriangle& t, double row,
                                                                            float* depthRow, int start,
                                                                            typename WindowLanes<N>::Mask inside) {
  using Depths = typename WindowLanes<N>::Depths;
  Depths stored;
  std::memcpy(&stored, depthRow + start, sizeof stored);
  const Depths incoming = depthsInRow<N>(clamp, t, row, start);
  const typename WindowLanes<N>::Mask pass = compareLanes<Func>(incoming, stored) & inside;
  if constexpr (WriteDepth) {
    const Depths result = pass ? incoming : stored;
    std::memcpy(depthRow + start, &result, sizeof result);
  }
  return pass;
}

// The same for row y of the framebuffer's depth.
template <int N, CompareFunc Func, bool WriteDepth>
[[gnu::always_inline]] inline typename WindowLanes<N>::Mask depthTestLanes(DepthClampRange clamp,
                                                                           const SetupTriangle& t, Framebuffer& fb,
                                                                           int start, int y,
                                                                           typename WindowLanes<N>::Mask inside) {
  float* depthRow = fb.depth().data() + fb.pixelIndex(0, y);
  return depthTestWindow<N, Func, WriteDepth>(clamp, t, rowDepth(t, y), depthRow, start, inside);
}

// A triangle at most kWindowColumns wide in a tile, wider than narrow, has
// its rows tested as vectors of this many 32-bit lanes when its edge values
// over the window fit in 32 bits (much as llvmpipe tests a small triangle's
// 4 x 4 blocks): fewer steps than finding each row's ends. The box field's
// light pass, whose triangles are 27 fragments on average: 567 to 498 M
// instructions, 37.6 to 31.1 ms.
constexpr int kWindowColumns = 8;

// Calls row(y, inside) for each row of [ya, yb] of a triangle within the
// window of N columns from `start` that holds [xa, xb], the lanes of
// `inside` set where the triangle covers the column's centre, and returns
// true; or returns false at once, calling nothing, when an edge value over
// the window leaves 32 bits. Edge functions are affine, so over the
// window's rows their extremes are at its corners; the lanes then step
// modulo 2^32, which gives every value in range exactly.
template <int N, class Row>
[[gnu::always_inline]] inline bool forEachWindowRow(const SetupTriangle& t, int start, int xa, int xb, int ya, int yb,
                                                    Row&& row) {
  using Lanes = WindowLanes<N>;
  typename Lanes::Edges edge[3] = {}, down[3] = {};
  typename Lanes::Mask column;
  for (int k = 0; k < N; ++k) column[k] = k;
  for (int i = 0; i < 3; ++i) {
    const int64_t corner = biasedEdge(t, i, start, ya), across = t.stepX[i] * (N - 1);
    const int64_t bottom = corner + t.stepY[i] * (yb - ya);
    const int64_t lo = std::min({corner, corner + across, bottom, bottom + across});
    const int64_t hi = std::max({corner, corner + across, bottom, bottom + across});
    if (lo < INT32_MIN || hi > INT32_MAX) return false;
    edge[i] = uint32_t(corner) + uint32_t(t.stepX[i]) * typename Lanes::Edges(column);
    down[i] = typename Lanes::Edges{} + uint32_t(t.stepY[i]);
  }
  const typename Lanes::Mask columns = (column >= xa - start) & (column <= xb - start);
  for (int y = ya; y <= yb; ++y) {
    row(y, (typename Lanes::Mask(edge[0] | edge[1] | edge[2]) >= 0) & columns);
    for (int i = 0; i < 3; ++i) edge[i] += down[i];
  }
  return true;
}

// Calls window(start, inside) for the columns [first, last] of a row as
// windows of N columns, `inside` the lanes of the window's columns that lie
// in [first, last] and were not in an earlier window: a row's last columns
// in a masked vector, where GCC 12 leaves a vectorised loop's remainder to
// one column at a time (up to 15 columns of a 16-float AVX-512 loop). The
// last window is moved left to end at the tile's edge, so that every
// window lies within the tile; the tile is at least N columns wide.
template <int N, class Window>
[[gnu::always_inline]] inline void forEachSpanWindow(const TileRect& tile, int first, int last, Window&& window) {
  typename WindowLanes<N>::Mask column;
  for (int k = 0; k < N; ++k) column[k] = k;
  for (int x = first; x <= last; x += N) {
    const int start = std::min(x, tile.x1 - N);
    window(start, (column >= x - start) & (column <= last - start));
  }
}

// Calls span(y, first, last) for each row of [ya, yb] in which the triangle
// covers the pixel centres [first, last] of [xa, xb]: a narrow triangle's
// rows pixel by pixel, a wider one's by walking each edge's bound down the
// rows without a division per row.
//
// Edge i holds at the x of a row where E(x) = E(xa) + stepX * (x - xa) >= 0
// (biased). With d = |stepX| and q = floor(E(xa) / d), that is x >= xa - q
// when stepX > 0 (ceil(-E / d) = -floor(E / d)), and x <= xa + q when
// stepX < 0. Down a column E grows by stepY = Q * d + R, with 0 <= R < d, so
// q grows by Q and its remainder r by R, and by one more when r reaches d:
// exact integers, two divisions per edge for the triangle's rows in a tile.
// The three stepX sum to zero (they are the edges' -dy around the
// triangle), so at most two edges bound a row's left end and at most two
// its right end: the four lanes of a vector, walked at once and without a
// branch. A lane no edge takes holds xa or -xb. An edge with stepX == 0 is
// horizontal, the same in every column of a row: it limits the rows instead.
template <class Span>
[[gnu::always_inline]] inline void forEachSpan(const SetupTriangle& t, int xa, int xb, int ya, int yb, Span&& span) {
  if (xb - xa < kNarrowColumns) {
    forEachNarrowSpan(t, xa, xb, ya, yb, span);
    return;
  }
  int64_t firstRow = ya, lastRow = yb;
  for (int i = 0; i < 3; ++i) {
    if (t.stepX[i] != 0) continue;
    // E(y) = E(ya) + stepY * (y - ya) >= 0.
    const int64_t start = biasedEdge(t, i, xa, ya), step = t.stepY[i];
    if (step > 0) {
      firstRow = std::max(firstRow, ya + ceilDiv(-start, step));
    } else if (step < 0) {
      lastRow = std::min(lastRow, ya + floorDivPositive(start, -step));
    } else if (start < 0) {
      return;
    }
  }
  if (firstRow > lastRow) return;
  // The right bounds are kept negated: then every lane's bound falls by its
  // quotient and by one on a carry, and a row's ends are two maxima,
  // first = max(xa, b0, b1) and last = -max(-xb, b2, b3), found across the
  // vector's lanes rather than four lanes taken out one by one.
  using Lanes = int64_t __attribute__((vector_size(32)));
  const Lanes ends = {xa, xa, -int64_t(xb), -int64_t(xb)};
  Lanes bound = ends, boundStep = {}, remainder = {}, remainderStep = {};
  Lanes divisor = {1, 1, 1, 1};  // a lane without an edge never carries
  int left = 0, right = 2;
  for (int i = 0; i < 3; ++i) {
    if (t.stepX[i] == 0) continue;
    const bool bindsLeft = t.stepX[i] > 0;
    const int lane = bindsLeft ? left++ : right++;
    const int64_t d = bindsLeft ? t.stepX[i] : -t.stepX[i];
    int64_t q, r, rowQuotient, rowRemainder;
    floorDivMod(biasedEdge(t, i, xa, int(firstRow)), d, q, r);
    floorDivMod(t.stepY[i], d, rowQuotient, rowRemainder);
    // The left bound xa - q falls by Q and the carry; the right one xa + q
    // rises by as much, so its negation falls.
    bound[lane] = bindsLeft ? xa - q : -(xa + q);
    boundStep[lane] = -rowQuotient;
    remainder[lane] = r;
    remainderStep[lane] = rowRemainder;
    divisor[lane] = d;
  }
  for (int y = int(firstRow); y <= int(lastRow); ++y) {
    const Lanes swapped = __builtin_shufflevector(bound, bound, 1, 0, 3, 2);
    const Lanes pairs = bound > swapped ? bound : swapped;
    const Lanes limits = pairs > ends ? pairs : ends;
    const int64_t first = limits[0], last = -limits[2];
    if (first <= last) span(y, int(first), int(last));
    remainder += remainderStep;
    const Lanes carry = remainder >= divisor;  // all ones (-1) where r reached d
    remainder -= carry & divisor;
    bound += boundStep + carry;
  }
}

// The span loop of a depth function and depth write mask, each a
// compile-time constant of its loop.
template <template <CompareFunc, bool> class Loop>
inline auto spanLoopFor(CompareFunc func, bool writeDepth) {
  auto pick = [writeDepth]<CompareFunc Func>() { return writeDepth ? Loop<Func, true>::fn : Loop<Func, false>::fn; };
  switch (func) {
    case CompareFunc::Never: return pick.template operator()<CompareFunc::Never>();
    case CompareFunc::Less: return pick.template operator()<CompareFunc::Less>();
    case CompareFunc::Equal: return pick.template operator()<CompareFunc::Equal>();
    case CompareFunc::LessEqual: return pick.template operator()<CompareFunc::LessEqual>();
    case CompareFunc::Greater: return pick.template operator()<CompareFunc::Greater>();
    case CompareFunc::NotEqual: return pick.template operator()<CompareFunc::NotEqual>();
    case CompareFunc::GreaterEqual: return pick.template operator()<CompareFunc::GreaterEqual>();
    case CompareFunc::Always: break;
  }
  return pick.template operator()<CompareFunc::Always>();
}

}  // namespace sl::raster
