#include "raster/stage5_coverage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "raster/simd_dispatch.h"
#include "raster/stage6_fragment.h"

namespace sl::raster {

namespace {

struct Fragment {
  int x, y;
  int64_t edge[3];  // unbiased edge function values (barycentric numerators)
};

// The depth plane at a row, then at a pixel of that row (clamped). Every
// loop below evaluates exactly these two, so they agree bit for bit, and
// none depends on where a tile starts.
// (The helpers the span loops call are always_inline: GCC does not inline a
// function built for the baseline into an SL_SIMD_CLONES clone by itself,
// and their calls cost the shadow volumes' pass a fifth of its time.)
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

float fragmentDepth(const DrawExecution& draw, const SetupTriangle& t, int x, int y) {
  return depthInRow(draw, t, rowDepth(t, y), x);
}

// Perspective-correct varyings (GL 4.5 §14.6.1 equation 14.9): weights are
// the screen-space barycentrics divided by each vertex's w, renormalised.
// The weights of a fragment, from its unbiased edge values (as doubles:
// exact, since they are integers below 2^51, conventions.h):
struct PerspectiveWeights {
  double b[3];
  double norm;  // 1 / (b[0] + b[1] + b[2])
};

PerspectiveWeights perspectiveWeights(const SetupTriangle& t, const double* edge) {
  PerspectiveWeights w;
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    w.b[i] = edge[i] * t.invArea2 * double(t.invW[i]);
    sum += w.b[i];
  }
  w.norm = 1.0 / sum;
  return w;
}

// ... one varying's value from them and its three vertex values (the one
// expression of both layouts, so that they give the same bits) ...
inline float weightedVarying(double b0, double b1, double b2, double norm, double v0, double v1, double v2) {
  return float((b0 * v0 + b1 * v1 + b2 * v2) * norm);
}

// ... and the n varyings they weight.
void interpolateVaryings(const PerspectiveWeights& w, const float* vertexVaryings, int n, float* out) {
  for (int k = 0; k < n; ++k) {
    out[k] = weightedVarying(w.b[0], w.b[1], w.b[2], w.norm, vertexVaryings[k], vertexVaryings[n + k],
                             vertexVaryings[2 * n + k]);
  }
}

// One fragment through stage 6.
void processFragment(const DrawExecution& draw, const SetupTriangle& t, const float* vertexVaryings,
                     const Fragment& f, Framebuffer& fb, RasterStats& stats) {
  const DrawCall& call = *draw.call;
  const RenderState& state = call.state;
  const size_t pixel = fb.pixelIndex(f.x, f.y);
  const float depth = fragmentDepth(draw, t, f.x, f.y);
  const bool shade = (call.fragmentShader || call.runShader) && fb.colorTargetCount() > 0;

  FragmentOut out;
  bool shaded = false;
  auto runShader = [&]() -> bool {
    float varyings[kMaxVaryings];
    const double edge[3] = {double(f.edge[0]), double(f.edge[1]), double(f.edge[2])};
    interpolateVaryings(perspectiveWeights(t, edge), vertexVaryings, call.varyingCount, varyings);
    shaded = true;
    if (call.runShader) {
      // A run of one: each varying's row holds one value (stride 1).
      const FragmentRun run{1, &f.x, &f.y, &depth, t.frontFacing, t.primitiveId, varyings, 1};
      FragmentRunOut runOut;
      for (int target = 0; target < fb.colorTargetCount(); ++target)
        runOut.color[size_t(target)] = &out.color[size_t(target)];
      call.runShader(run, runOut);
      return true;
    }
    FragmentIn in{f.x, f.y, depth, t.frontFacing, t.primitiveId, varyings};
    return call.fragmentShader(in, out);
  };
  // Late tests: a shader that may discard runs first, and a discarded
  // fragment changes nothing (GL 4.5 §15.2.4 and §17.3, early tests only
  // where they cannot change the result).
  if (call.shaderMayDiscard && call.fragmentShader && !runShader()) return;

  // Stencil test, then depth test, then the stencil update for the outcome.
  // No stencil buffer: the test passes and nothing is written (§17.3.5);
  // no depth buffer: the depth test passes (§17.3.6).
  const bool stencilOn = state.stencil.enabled && fb.hasStencil();
  const bool depthOn = state.depth.testEnabled && fb.hasDepth();
  const StencilFace& face = t.frontFacing ? state.stencil.front : state.stencil.back;
  if (stencilOn) {
    uint8_t& stored = fb.stencil()[pixel];
    if (!stencilTest(face, stored)) {
      const uint8_t updated = applyStencilOp(face.stencilFail, face, stored);
      stats.stencilWrites += updated != stored;
      stored = updated;
      return;
    }
  }
  const bool depthPass = !depthOn || compare<float>(state.depth.func, depth, fb.depth()[pixel]);
  if (stencilOn) {
    uint8_t& stored = fb.stencil()[pixel];
    const uint8_t updated = applyStencilOp(depthPass ? face.depthPass : face.depthFail, face, stored);
    stats.stencilWrites += updated != stored;
    stored = updated;
  }
  if (!depthPass) return;
  if (depthOn && state.depth.writeMask) fb.depth()[pixel] = depth;
  ++stats.fragmentsPassed;

  if (!shade) return;
  if (!shaded && !runShader()) return;  // cannot discard here: shaderMayDiscard was false
  for (int target = 0; target < fb.colorTargetCount(); ++target) {
    glm::vec4& dst = fb.color(target)[pixel];
    dst = applyColorMask(state.colorMask, blend(state.blend, out.color[size_t(target)], dst), dst);
  }
}

}  // namespace

void rasterizeTriangleReference(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats) {
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  for (int y = ya; y <= yb; ++y) {
    // Biased edge values: covered when all three are >= 0.
    int64_t e[3];
    for (int i = 0; i < 3; ++i) e[i] = t.stepX[i] * xa + t.stepY[i] * y + t.offset[i] - t.bias[i];
    for (int x = xa; x <= xb; ++x) {
      if ((e[0] | e[1] | e[2]) >= 0) {
        ++stats.fragmentsCovered;
        const Fragment f{x, y, {e[0] + t.bias[0], e[1] + t.bias[1], e[2] + t.bias[2]}};
        processFragment(draw, t, triangleVaryings, f, fb, stats);
      }
      for (int i = 0; i < 3; ++i) e[i] += t.stepX[i];
    }
  }
}


namespace {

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

// Rows are classified in bands of this many (hierarchical rejection): an
// edge function is affine, so over a rectangle of pixel centres its extremes
// are at the corners. A band outside one edge is skipped whole; an edge that
// is non-negative at all four corners holds for every pixel of the band and
// is not evaluated in its rows.
constexpr int kBandRows = 8;
// Bit i set: edge i may exclude pixels of the band [xa, xa + width] x
// [ya, ya + height], whose corner (xa, ya) has the biased edge values
// corner[i]. Returns false when one edge excludes them all.
[[gnu::always_inline]] inline bool classifyBand(const SetupTriangle& t, const int64_t* corner, int width, int height,
                                                unsigned& partialEdges) {
  partialEdges = 0;
  for (int i = 0; i < 3; ++i) {
    // The other corners from the steps: the same integers.
    const int64_t c00 = corner[i], across = t.stepX[i] * width, down = t.stepY[i] * height;
    const int64_t c10 = c00 + across, c01 = c00 + down, c11 = c10 + down;
    if (std::max({c00, c10, c01, c11}) < 0) return false;
    if (std::min({c00, c10, c01, c11}) < 0) partialEdges |= 1u << i;
  }
  return true;
}

// The covered pixels of a row within [xa, xb], exactly, testing only the
// edges in partialEdges, from rowStart[i], biased edge i at (xa, row): each
// edge function is affine in x, so "E_i(x) - bias_i >= 0" is a half-line of
// x found by one integer division, and the span is the intersection of the
// half-lines.
[[gnu::always_inline]] inline bool coveredSpan(const SetupTriangle& t, int xa, int xb, const int64_t* rowStart,
                                               unsigned partialEdges, int& first, int& last) {
  int64_t lo = xa, hi = xb;
  for (int i = 0; i < 3; ++i) {
    if (!(partialEdges & (1u << i))) continue;
    const int64_t base = rowStart[i];
    const int64_t step = t.stepX[i];
    if (step == 0) {
      if (base < 0) return false;
    } else if (step > 0) {
      lo = std::max(lo, xa + ceilDiv(-base, step));
    } else {
      hi = std::min(hi, xa + floorDivPositive(base, -step));
    }
  }
  first = int(lo);
  last = int(hi);
  return lo <= hi;
}

// floor(a / d) and a's remainder a - floor(a / d) * d in [0, d), for d > 0.
[[gnu::always_inline]] inline void floorDivMod(int64_t a, int64_t d, int64_t& quotient, int64_t& remainder) {
  quotient = a / d;
  remainder = a % d;
  const bool below = remainder < 0;  // truncation rounded a negative a up
  quotient -= below;
  remainder += below ? d : 0;
}

// Walking the rows of a triangle without a division per row. Edge i holds
// at the x of a row where E(x) = E(xa) + stepX * (x - xa) >= 0 (biased).
// With d = |stepX| and q = floor(E(xa) / d), that is x >= xa - q when
// stepX > 0 (ceil(-E / d) = -floor(E / d)), and x <= xa + q when stepX < 0:
// coveredSpan's bounds. Down a column E grows by stepY = Q * d + R, with
// 0 <= R < d, so q grows by Q and its remainder r by R, and by one more
// when r reaches d: exact integers, one division per edge for the whole
// triangle and one at each band's first row instead of one per row. The
// shadow volumes' slivers have tens of rows of a few columns in a tile.
struct EdgeWalk {
  int64_t divisor = 0, rowQuotient = 0, rowRemainder = 0;  // d, Q, R
};

// Calls span(y, first, last) for each row of [ya, yb] in which the triangle
// covers the pixel centres [first, last] of [xa, xb]: bands of rows
// classified by their corners, then each row's span exactly.
template <class Span>
[[gnu::always_inline]] inline void forEachSpan(const SetupTriangle& t, int xa, int xb, int ya, int yb, Span&& span) {
  // A small triangle is one band: classifying it would cost more than the
  // divisions it could save, so all three edges are tested in its rows.
  const bool small = yb - ya < kBandRows && xb - xa < kBandRows;
  // Walked from three rows on: below that, the walk's own divisions would
  // be as many as those it saves.
  const bool walk = yb - ya >= 2;
  EdgeWalk edges[3];
  if (walk) {
    for (int i = 0; i < 3; ++i) {
      if (t.stepX[i] == 0) continue;
      edges[i].divisor = t.stepX[i] > 0 ? t.stepX[i] : -t.stepX[i];
      floorDivMod(t.stepY[i], edges[i].divisor, edges[i].rowQuotient, edges[i].rowRemainder);
    }
  }
  for (int bandY = ya; bandY <= yb; bandY += kBandRows) {
    const int bandEnd = std::min(yb, bandY + kBandRows - 1);
    // Biased edge values at the start of each row, from the band's corner
    // and stepped down the band (integer steps: exact).
    int64_t rowStart[3];
    for (int i = 0; i < 3; ++i) rowStart[i] = biasedEdge(t, i, xa, bandY);
    unsigned partialEdges = 0b111;
    if (!small && !classifyBand(t, rowStart, xb - xa, bandEnd - bandY, partialEdges)) continue;
    if (!walk || !partialEdges) {
      for (int y = bandY; y <= bandEnd; ++y) {
        int first = xa, last = xb;
        if (!partialEdges || coveredSpan(t, xa, xb, rowStart, partialEdges, first, last)) span(y, first, last);
        for (int i = 0; i < 3; ++i) rowStart[i] += t.stepY[i];
      }
      continue;
    }
    int64_t quotient[3] = {}, remainder[3] = {};
    for (int i = 0; i < 3; ++i)
      if ((partialEdges & (1u << i)) && edges[i].divisor)
        floorDivMod(rowStart[i], edges[i].divisor, quotient[i], remainder[i]);
    for (int y = bandY; y <= bandEnd; ++y) {
      int64_t lo = xa, hi = xb;
      bool inside = true;
      for (int i = 0; i < 3; ++i) {
        if (!(partialEdges & (1u << i))) continue;
        if (t.stepX[i] > 0) {
          lo = std::max(lo, xa - quotient[i]);
        } else if (t.stepX[i] < 0) {
          hi = std::min(hi, xa + quotient[i]);
        } else {
          inside = inside && rowStart[i] >= 0;
        }
        quotient[i] += edges[i].rowQuotient;
        remainder[i] += edges[i].rowRemainder;
        const bool carry = remainder[i] >= edges[i].divisor;
        quotient[i] += carry;
        remainder[i] -= carry ? edges[i].divisor : 0;
        rowStart[i] += t.stepY[i];
      }
      if (inside && lo <= hi) span(y, int(lo), int(hi));
    }
  }
}

// Depth-only fragments (no shader to run, no stencil): the shadow-map pass.
// Branch-free, so the compiler vectorises it: a failed test stores back the
// value it read (the tile is this worker's alone), and the counts are summed
// in 32 bits over a span of at most a tile's width.
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void depthOnlySpan(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, float* depthRow,
                   RasterStats& stats) {
  const double row = rowDepth(t, y);
  uint32_t passed = 0;
  for (int x = first; x <= last; ++x) {
    const float depth = depthInRow(draw, t, row, x);
    const float stored = depthRow[x];
    const bool pass = compare<float>(Func, depth, stored);
    if constexpr (WriteDepth) depthRow[x] = pass ? depth : stored;
    passed += pass;
  }
  stats.fragmentsPassed += passed;
}

// The early tests of a span with the stencil test on: processFragment's
// stencil test, depth test, stencil update and depth write, in the same
// order, without the per-pixel edge values only a shader's varyings need.
// Shader-less, it is the stencil passes of shadow volumes and mirrors; with
// `passingX`, the columns and depths that passed are kept for a ShadedBatch.
// Returns how many passed.
int stencilSpan(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, bool depthOn,
                Framebuffer& fb, RasterStats& stats, int* passingX = nullptr, float* passingDepth = nullptr) {
  const DepthState& depthState = draw.call->state.depth;
  const StencilFace& face = t.frontFacing ? draw.call->state.stencil.front : draw.call->state.stencil.back;
  const size_t rowStart = fb.pixelIndex(0, y);
  uint8_t* stencilRow = fb.stencil().data() + rowStart;
  float* depthRow = depthOn ? fb.depth().data() + rowStart : nullptr;
  const double row = rowDepth(t, y);
  int passed = 0;
  uint64_t writes = 0;
  for (int x = first; x <= last; ++x) {
    const uint8_t stored = stencilRow[x];
    if (!stencilTest(face, stored)) {
      const uint8_t updated = applyStencilOp(face.stencilFail, face, stored);
      writes += updated != stored;
      stencilRow[x] = updated;
      continue;
    }
    bool depthPass = true;
    float depth = 0.0f;
    if (depthOn || passingX) depth = depthInRow(draw, t, row, x);
    if (depthOn) depthPass = compare<float>(depthState.func, depth, depthRow[x]);
    const uint8_t updated = applyStencilOp(depthPass ? face.depthPass : face.depthFail, face, stored);
    writes += updated != stored;
    stencilRow[x] = updated;
    if (!depthPass) continue;
    if (depthOn && depthState.writeMask) depthRow[x] = depth;
    if (passingX) {
      passingX[passed] = x;
      passingDepth[passed] = depth;
    }
    ++passed;
  }
  stats.fragmentsPassed += uint64_t(passed);
  stats.stencilWrites += writes;
  return passed;
}

// The early depth test of a shaded span without the stencil test, keeping
// the columns and depths that pass. Branch-free, like depthOnlySpan: every
// column is stored, and the count moves past those that passed. Without a
// depth test it is the ALWAYS loop that writes nothing.
template <CompareFunc Func, bool WriteDepth>
int earlyDepthSpan(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, float* depthRow,
                   int* passingX, float* passingDepth) {
  const double row = rowDepth(t, y);
  int passing = 0;
  for (int x = first; x <= last; ++x) {
    const float depth = depthInRow(draw, t, row, x);
    const bool pass = Func == CompareFunc::Always || compare<float>(Func, depth, depthRow[x]);
    if constexpr (WriteDepth) depthRow[x] = pass ? depth : depthRow[x];
    passingX[passing] = x;
    passingDepth[passing] = depth;
    passing += int(pass);
  }
  return passing;
}

using EarlyDepthSpanFn = int (*)(const DrawExecution&, const SetupTriangle&, int, int, int, float*, int*, float*);

// Visible-only shading's first pass over a span (stage5_coverage.h): the
// early depth test and depth write of earlyDepthSpan, recording `id` where a
// fragment passes instead of keeping it. Branch-free, like depthOnlySpan.
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
uint32_t visibilitySpan(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, float* depthRow,
                        int32_t* winnerAtFirst, int32_t id) {
  const double row = rowDepth(t, y);
  uint32_t passed = 0;
  for (int x = first; x <= last; ++x) {
    const float depth = depthInRow(draw, t, row, x);
    const bool pass = Func == CompareFunc::Always || compare<float>(Func, depth, depthRow[x]);
    if constexpr (WriteDepth) depthRow[x] = pass ? depth : depthRow[x];
    int32_t& winner = winnerAtFirst[x - first];
    winner = pass ? id : winner;
    passed += pass;
  }
  return passed;
}

using VisibilitySpanFn = uint32_t (*)(const DrawExecution&, const SetupTriangle&, int, int, int, float*, int32_t*,
                                      int32_t);

// A fragment's color replaces what is stored: no blending, every channel
// written.
bool overwritesColor(const RenderState& state) {
  return !state.blend.enabled && state.colorMask.r && state.colorMask.g && state.colorMask.b && state.colorMask.a;
}

// Shaded fragments with early tests (every technique's camera pass, and the
// mirrors' stencil-masked passes): processFragment's tests, varyings, shader
// and color write, as sweeps over a batch of fragments. The tests run row by
// row as the triangle's spans come, keeping the fragments that passed; then
// the batch's perspective weights, its varyings, and the shader on each (or
// on all, a run shader). A triangle's pixels are distinct, so testing them
// all before shading any gives processFragment's bytes. Sweeps of
// independent fragments, rather than one fragment's dependent chain after
// another, let the core overlap them and vectorise, and a batch gathers the
// short rows of a small triangle into one: the peer's camera pass took
// 25 % less with row sweeps, and 30 % less again with batches and run
// shaders.
struct ShadedBatch {
  static constexpr int kCapacity = kMaxTileSize;  // at least one row of a tile
  int count = 0;
  int x[kCapacity], y[kCapacity];
  float depth[kCapacity];
};

// The early tests of one span, adding what passes to the batch (which has
// room for the span).
void testSpanIntoBatch(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, bool stencilOn,
                       EarlyDepthSpanFn earlyDepth, bool depthOn, Framebuffer& fb, RasterStats& stats,
                       ShadedBatch& batch) {
  int* x = batch.x + batch.count;
  float* depth = batch.depth + batch.count;
  int passed = 0;
  if (stencilOn) {
    passed = stencilSpan(draw, t, first, last, y, depthOn, fb, stats, x, depth);
  } else {
    float* depthRow = depthOn ? fb.depth().data() + fb.pixelIndex(0, y) : nullptr;
    passed = earlyDepth(draw, t, first, last, y, depthRow, x, depth);
    stats.fragmentsPassed += uint64_t(passed);
  }
  std::fill_n(batch.y + batch.count, passed, y);
  batch.count += passed;
}

// Shades the batch's fragments and writes their colors; empties it.
SL_SIMD_CLONES
void shadeBatch(const DrawExecution& draw, const SetupTriangle& t, const float* vertexVaryings, ShadedBatch& batch,
                Framebuffer& fb) {
  const int count = batch.count;
  batch.count = 0;
  if (count == 0) return;
  const DrawCall& call = *draw.call;
  const RenderState& state = call.state;
  const int targets = fb.colorTargetCount();
  const bool plainWrite = overwritesColor(state);
  // The edge values in doubles, so that the sweep vectorises (there is no
  // vector conversion from int64 below AVX-512): the integers stepX * x,
  // stepY * y, offset and their sums are below 2^51 (conventions.h), so
  // each double operation is exact and gives the integer edge value.
  double stepX[3], stepY[3], offset[3];
  for (int i = 0; i < 3; ++i) {
    stepX[i] = double(t.stepX[i]);
    stepY[i] = double(t.stepY[i]);
    offset[i] = double(t.offset[i]);
  }
  const int n = call.varyingCount;
  // The weights as structure of arrays, so that the varyings' sweep below
  // reads each one contiguously.
  double b0[ShadedBatch::kCapacity], b1[ShadedBatch::kCapacity], b2[ShadedBatch::kCapacity],
      norm[ShadedBatch::kCapacity];
  for (int k = 0; k < count; ++k) {
    double edge[3];
    for (int i = 0; i < 3; ++i) edge[i] = stepX[i] * double(batch.x[k]) + (stepY[i] * double(batch.y[k]) + offset[i]);
    const PerspectiveWeights w = perspectiveWeights(t, edge);
    b0[k] = w.b[0];
    b1[k] = w.b[1];
    b2[k] = w.b[2];
    norm[k] = w.norm;
  }
  auto write = [&](int target, int k, const glm::vec4& color) {
    glm::vec4& dst = fb.color(target)[fb.pixelIndex(batch.x[k], batch.y[k])];
    dst = plainWrite ? color : applyColorMask(state.colorMask, blend(state.blend, color, dst), dst);
  };
  float varyings[ShadedBatch::kCapacity * kMaxVaryings];
  if (call.runShader) {
    // Varying j of fragment k at varyings[j * count + k], one varying at a
    // time.
    for (int j = 0; j < n; ++j) {
      const double v0 = vertexVaryings[j], v1 = vertexVaryings[n + j], v2 = vertexVaryings[2 * n + j];
      float* row = varyings + size_t(j) * size_t(count);
      for (int k = 0; k < count; ++k) row[k] = weightedVarying(b0[k], b1[k], b2[k], norm[k], v0, v1, v2);
    }
    const FragmentRun run{count, batch.x, batch.y, batch.depth, t.frontFacing, t.primitiveId, varyings, count};
    // Zeroed, as FragmentOut is, so that a target the shader leaves alone
    // gets the same bytes either way.
    glm::vec4 colors[kMaxColorTargets][ShadedBatch::kCapacity];
    FragmentRunOut out;
    for (int target = 0; target < targets; ++target) {
      std::fill_n(colors[target], count, glm::vec4(0.0f));
      out.color[size_t(target)] = colors[target];
    }
    call.runShader(run, out);
    for (int target = 0; target < targets; ++target)
      for (int k = 0; k < count; ++k) write(target, k, colors[target][k]);
    return;
  }
  for (int k = 0; k < count; ++k) {
    const PerspectiveWeights w{{b0[k], b1[k], b2[k]}, norm[k]};
    interpolateVaryings(w, vertexVaryings, n, varyings + size_t(k) * size_t(n));
  }
  for (int k = 0; k < count; ++k) {
    const FragmentIn in{batch.x[k], batch.y[k], batch.depth[k], t.frontFacing, t.primitiveId,
                        varyings + size_t(k) * size_t(n)};
    FragmentOut out;
    call.fragmentShader(in, out);  // cannot discard: shaderMayDiscard is false
    for (int target = 0; target < targets; ++target) write(target, k, out.color[size_t(target)]);
  }
}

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
DepthOutcome depthOutcome(const DrawExecution& draw, const SetupTriangle& t, int xa, int xb, int ya, int yb,
                          float least, float greatest) {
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

// One step of the stencil at the columns [first, last] of a row, at most
// kStencilWindow of them, as one vector of kStencilWindow bytes within the
// tile (which ends at column tileX1 and is this worker's, so the bytes
// around the span are read and stored back unchanged): no loop, whose exit
// after a varying few columns the branch predictor keeps missing. The
// shadow volumes' spans are 4.4 columns on average; this took their
// all-failing spans from 1.6 ns a fragment to ... Returns how many values
// changed.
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

// Shadow volumes' stencil passes: the stencil test ALWAYS passes, and both
// depth outcomes wrap the count by a constant (z-pass and z-fail, each face).
// stencilSpan's result, exactly as applyStencilOp computes it, for a whole
// triangle in a tile: the volumes are thin slivers (the peer's box field has
// 60 M spans a frame of 4.4 columns on average), so the counters stay in
// registers across rows. With depth bounds (no depth writes), a triangle
// whose fragments all pass or all fail takes one step everywhere, without a
// depth per pixel; a step of zero (z-fail's KEEP on a pass) is not even
// stored. (Only zero: a step with no bit under the write mask can still
// carry into one, 0x8F + 1 under 0xF0.)

// A triangle whose fragments in the tile all pass (or all fail) the depth
// test: one step everywhere.
SL_SIMD_CLONES
[[gnu::noinline]] void stepStencilTriangle(const SetupTriangle& t, const TileRect& tile, int xa, int xb, int ya,
                                           int yb, uint8_t step, uint8_t writeMask, Framebuffer& fb,
                                           uint64_t& covered, uint64_t& writes) {
  const uint8_t kept = uint8_t(~writeMask);
  uint64_t coveredHere = 0, writesHere = 0;
  const bool changes = step != 0;
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
    coveredHere += uint64_t(last - first + 1);
    if (!changes) return;
    uint8_t* stencilRow = fb.stencil().data() + fb.pixelIndex(0, y);
    if (last - first < kStencilWindow && tile.x1 - tile.x0 >= kStencilWindow) {
      writesHere += stepStencilWindow(stencilRow, first, last, tile.x1, step, writeMask);
      return;
    }
    for (int x = first; x <= last; ++x) {
      const uint8_t stored = stencilRow[x];
      const uint8_t updated = uint8_t((stored & kept) | (uint8_t(stored + step) & writeMask));
      writesHere += updated != stored;
      stencilRow[x] = updated;
    }
  });
  covered = coveredHere;
  writes = writesHere;
}

template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void wrappingStencilTriangle(const DrawExecution& draw, const SetupTriangle& t, const TileRect& tile,
                             TileDepthBounds* depthBounds, uint8_t passStep, uint8_t failStep, uint8_t writeMask,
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
  const uint8_t kept = uint8_t(~writeMask);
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
      const uint8_t stepped = uint8_t(stored + (pass ? passStep : failStep));
      const uint8_t updated = uint8_t((stored & kept) | (stepped & writeMask));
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

using WrappingStencilTriangleFn = void (*)(const DrawExecution&, const SetupTriangle&, const TileRect&,
                                           TileDepthBounds*, uint8_t, uint8_t, uint8_t, Framebuffer&, RasterStats&);
using DepthOnlySpanFn = void (*)(const DrawExecution&, const SetupTriangle&, int, int, int, float*, RasterStats&);

// The span loop of a depth function and depth write mask, each a
// compile-time constant of its loop.
template <template <CompareFunc, bool> class Loop>
auto spanLoopFor(CompareFunc func, bool writeDepth) {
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

template <CompareFunc Func, bool WriteDepth>
struct DepthOnlyLoop {
  static constexpr DepthOnlySpanFn fn = depthOnlySpan<Func, WriteDepth>;
};
template <CompareFunc Func, bool WriteDepth>
struct EarlyDepthLoop {
  static constexpr EarlyDepthSpanFn fn = earlyDepthSpan<Func, WriteDepth>;
};
template <CompareFunc Func, bool WriteDepth>
struct VisibilityLoop {
  static constexpr VisibilitySpanFn fn = visibilitySpan<Func, WriteDepth>;
};
template <CompareFunc Func, bool WriteDepth>
struct WrappingStencilLoop {
  static constexpr WrappingStencilTriangleFn fn = wrappingStencilTriangle<Func, WriteDepth>;
};

}  // namespace

void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats, const VisibilityRecord* record,
                       TileDepthBounds* depthBounds) {
  const DrawCall& call = *draw.call;
  // (A run shader cannot discard: Rasterizer::draw refuses it.)
  const bool runsShader =
      (call.fragmentShader || call.runShader) && (call.shaderMayDiscard || fb.colorTargetCount() > 0);
  const bool stencilOn = call.state.stencil.enabled && fb.hasStencil();
  const bool depthOn = call.state.depth.testEnabled && fb.hasDepth();
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  const DepthOnlySpanFn depthOnly =
      !runsShader && !stencilOn && depthOn ? spanLoopFor<DepthOnlyLoop>(call.state.depth.func, call.state.depth.writeMask)
                                            : nullptr;
  // A shader-less stencil pass whose face always passes the stencil test
  // and wraps by constant steps (shadow volumes) takes the branch-free loop.
  if (!runsShader && stencilOn && depthOn) {
    const StencilFace& face = t.frontFacing ? call.state.stencil.front : call.state.stencil.back;
    const std::optional<uint8_t> onPass = wrappingStep(face.depthPass, face), onFail = wrappingStep(face.depthFail, face);
    if (face.func == CompareFunc::Always && onPass && onFail) {
      const WrappingStencilTriangleFn wrapping =
          spanLoopFor<WrappingStencilLoop>(call.state.depth.func, call.state.depth.writeMask);
      wrapping(draw, t, tile, depthBounds, *onPass, *onFail, face.writeMask, fb, stats);
      return;
    }
  }
  const bool shadedEarly = runsShader && !call.shaderMayDiscard && fb.colorTargetCount() > 0 && !record;
  const VisibilitySpanFn visibility =
      !record ? nullptr
      : depthOn ? spanLoopFor<VisibilityLoop>(call.state.depth.func, call.state.depth.writeMask)
                : VisibilityLoop<CompareFunc::Always, false>::fn;
  const EarlyDepthSpanFn earlyDepth =
      !shadedEarly ? nullptr
      : depthOn    ? spanLoopFor<EarlyDepthLoop>(call.state.depth.func, call.state.depth.writeMask)
                   : EarlyDepthLoop<CompareFunc::Always, false>::fn;
  ShadedBatch batch;
  auto span = [&](int y, int first, int last) {
    stats.fragmentsCovered += uint64_t(last - first + 1);
    if (depthOnly) {
      depthOnly(draw, t, first, last, y, fb.depth().data() + fb.pixelIndex(0, y), stats);
    } else if (!runsShader && stencilOn) {
      stencilSpan(draw, t, first, last, y, depthOn, fb, stats);
    } else if (visibility) {
      float* depthRow = depthOn ? fb.depth().data() + fb.pixelIndex(0, y) : nullptr;
      int32_t* winnerAtFirst =
          record->tileWinners + size_t(y - tile.y0) * size_t(tile.x1 - tile.x0) + size_t(first - tile.x0);
      stats.fragmentsPassed += visibility(draw, t, first, last, y, depthRow, winnerAtFirst, record->id);
    } else if (shadedEarly) {
      if (batch.count + (last - first + 1) > ShadedBatch::kCapacity) shadeBatch(draw, t, triangleVaryings, batch, fb);
      testSpanIntoBatch(draw, t, first, last, y, stencilOn, earlyDepth, depthOn, fb, stats, batch);
    } else {
      for (int x = first; x <= last; ++x) {
        Fragment f{x, y, {}};
        for (int i = 0; i < 3; ++i) f.edge[i] = t.stepX[i] * x + t.stepY[i] * y + t.offset[i];
        processFragment(draw, t, triangleVaryings, f, fb, stats);
      }
    }
  };
  forEachSpan(t, xa, xb, ya, yb, span);
  if (shadedEarly) shadeBatch(draw, t, triangleVaryings, batch, fb);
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

bool shadesVisibleOnly(const DrawCall& call, const Framebuffer& fb) {
  const RenderState& state = call.state;
  const bool shaded = (call.fragmentShader || call.runShader) && fb.colorTargetCount() > 0;
  return shaded && overwritesColor(state) && !call.shaderMayDiscard && !(state.stencil.enabled && fb.hasStencil());
}

void shadeVisible(const DrawExecution& draw, const SetupTriangle& t, const float* triangleVaryings, const int32_t* x,
                  const int32_t* y, int count, Framebuffer& fb) {
  ShadedBatch batch;
  for (int start = 0; start < count; start += ShadedBatch::kCapacity) {
    batch.count = std::min(ShadedBatch::kCapacity, count - start);
    for (int k = 0; k < batch.count; ++k) {
      batch.x[k] = x[start + k];
      batch.y[k] = y[start + k];
      batch.depth[k] = fragmentDepth(draw, t, batch.x[k], batch.y[k]);
    }
    shadeBatch(draw, t, triangleVaryings, batch, fb);
  }
}

}  // namespace sl::raster
