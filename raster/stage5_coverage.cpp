#include "raster/stage5_coverage.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <type_traits>

#include "raster/simd_dispatch.h"
#include "raster/stage5_depth_only.h"
#include "raster/stage5_spans.h"
#include "raster/stage5_wrapping_stencil.h"
#include "raster/stage6_fragment.h"

namespace sl::raster {

namespace {

struct Fragment {
  int x, y;
  int64_t edge[3];  // unbiased edge function values (barycentric numerators)
};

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
void interpolateVaryings(const PerspectiveWeights& w, const TriangleVaryings& varyings, int n, float* out) {
  for (int k = 0; k < n; ++k) {
    out[k] = weightedVarying(w.b[0], w.b[1], w.b[2], w.norm, varyings.vertex[0][k], varyings.vertex[1][k],
                             varyings.vertex[2][k]);
  }
}

// One fragment through stage 6.
void processFragment(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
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
    interpolateVaryings(perspectiveWeights(t, edge), triangleVaryings, call.varyingCount, varyings);
    shaded = true;
    if (call.runShader) {
      // A run of one: each varying's row holds one value (stride 1).
      const FragmentRun run{1, &f.x, &f.y, &depth, &t.frontFacing, &t.primitiveId, varyings, 1};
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

void rasterizeTriangleReference(const DrawExecution& draw, const SetupTriangle& t,
                                const TriangleVaryings& triangleVaryings, const TileRect& tile, Framebuffer& fb,
                                RasterStats& stats) {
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
[[gnu::always_inline]] inline uint32_t visibilityFragments(const DrawExecution& draw, const SetupTriangle& t, int first,
                                                           int last, int y, float* depthRow, int32_t* winnerAtFirst,
                                                           int32_t id) {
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

// The same for one span, for rasterizeTriangle (the traced tile).
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
uint32_t visibilitySpan(const DrawExecution& draw, const SetupTriangle& t, int first, int last, int y, float* depthRow,
                        int32_t* winnerAtFirst, int32_t id) {
  return visibilityFragments<Func, WriteDepth>(draw, t, first, last, y, depthRow, winnerAtFirst, id);
}

struct FragmentCounts {
  uint64_t covered, passed;
};

// visibilityBin's triangles wider than a window in a tile, row by row: in
// windows of kWindowColumns (forEachSpanWindow), not visibilityFragments'
// loop, whose last columns GCC leaves scalar; the loop only where the tile
// is narrower than a window, or for a draw that reads no depth. zdm2's
// camera pass 29.9 to 28.2 ms, the box field's 47.7 to 46.7, the spheres'
// 85.2 to 86.3: the spheres have almost no such triangles, yet
// visibilityBin's code for their others ran 12 % more instructions with
// this path added (13 % with it inlined, hence the call).
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES [[gnu::noinline]] FragmentCounts visibilityWideRows(const DrawExecution& draw, const SetupTriangle& t,
                                                                   const TileRect& tile, int xa, int xb, int ya,
                                                                   int yb, Framebuffer& fb,
                                                                   const VisibilityRecord& record, int32_t id) {
  constexpr bool readsDepth = Func != CompareFunc::Always || WriteDepth;
  const size_t tileWidth = size_t(tile.x1 - tile.x0);
  uint64_t covered = 0, passed = 0;
  if (readsDepth && windowStart<kWindowColumns>(xa, tile) >= 0) {
    using Mask = WindowLanes<kWindowColumns>::Mask;
    const DepthClampRange clamp = depthClampOf(draw);
    Mask passes = {};  // minus each lane's passes, summed once per triangle
    const Mask winnerId = Mask{} + id;
    forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
      covered += uint64_t(last - first + 1);
      const double row = rowDepth(t, y);
      float* depthRow = fb.depth().data() + fb.pixelIndex(0, y);
      int32_t* winnerRow = record.tileWinners + size_t(y - tile.y0) * tileWidth;
      forEachSpanWindow<kWindowColumns>(tile, first, last, [&](int from, const Mask& inside) {
        const Mask pass = depthTestWindow<kWindowColumns, Func, WriteDepth>(clamp, t, row, depthRow, from, inside);
        int32_t* winners = winnerRow + (from - tile.x0);
        Mask winner;
        std::memcpy(&winner, winners, sizeof winner);
        winner = pass ? winnerId : winner;
        std::memcpy(winners, &winner, sizeof winner);
        passes += pass;
      });
    });
    return {covered, setLanes(passes)};
  }
  forEachSpan(t, xa, xb, ya, yb, [&](int y, int first, int last) {
    covered += uint64_t(last - first + 1);
    float* depthRow = readsDepth ? fb.depth().data() + fb.pixelIndex(0, y) : nullptr;
    int32_t* winnerAtFirst = record.tileWinners + size_t(y - tile.y0) * tileWidth + size_t(first - tile.x0);
    passed += visibilityFragments<Func, WriteDepth>(draw, t, first, last, y, depthRow, winnerAtFirst, id);
  });
  return {covered, passed};
}

// The first pass over a tile's bin of one chunk: each triangle unpacked and
// tested in one cloned call for the whole bin, as depthOnlyBin does it, its
// id the record's plus its place in the bin. Without a depth test (Always,
// no write) no depth row is read.
template <CompareFunc Func, bool WriteDepth>
SL_SIMD_CLONES
void visibilityBin(const DrawExecution& draw, const PackedTriangle* triangles, const uint32_t* entries, size_t count,
                   const TileRect& tile, Framebuffer& fb, RasterStats& stats, const VisibilityRecord& record) {
  constexpr bool readsDepth = Func != CompareFunc::Always || WriteDepth;
  const size_t tileWidth = size_t(tile.x1 - tile.x0);
  uint64_t covered = 0, passed = 0;
  const DepthClampRange clamp = depthClampOf(draw);
  for (size_t e = 0; e < count; ++e) {
    if (e + kPrefetchAhead < count) __builtin_prefetch(&triangles[entries[e + kPrefetchAhead]]);
    const SetupTriangle t = unpack(triangles[entries[e]], nullptr);
    const int32_t id = record.id + int32_t(e);
    const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
    const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
    // A row of a window of columns from `from` as one vector, as in the
    // depth-only pass. The lambdas take masks by reference: one that is not
    // inlined (a sanitizer build's) is built for the baseline, which passes
    // a 32-byte vector by value differently from the AVX2 clone calling it.
    auto windowRow = [&](int from, int y, const auto& inside) {
      using Mask = std::remove_cvref_t<decltype(inside)>;
      constexpr int kLanes = sizeof(Mask) / sizeof(int32_t);
      Mask pass = inside;
      if constexpr (readsDepth) pass = depthTestLanes<kLanes, Func, WriteDepth>(clamp, t, fb, from, y, inside);
      int32_t* winners = record.tileWinners + size_t(y - tile.y0) * tileWidth + size_t(from - tile.x0);
      Mask winner;
      std::memcpy(&winner, winners, sizeof winner);
      winner = pass ? Mask{} + id : winner;
      std::memcpy(winners, &winner, sizeof winner);
      covered += setLanes(inside);
      passed += setLanes(pass);
    };
    const int start = windowStart<kNarrowColumns>(xa, tile);
    if (xb - xa < kNarrowColumns && start >= 0) {
      forEachNarrowRow(t, start, xa, xb, ya, yb,
                       [&](int y, unsigned inside) { windowRow(start, y, laneMask(inside)); });
      continue;
    }
    if (xb - xa < kWindowColumns) {
      using Mask = WindowLanes<kWindowColumns>::Mask;
      const int from = windowStart<kWindowColumns>(xa, tile);
      auto row = [&](int y, const Mask& inside) { windowRow(from, y, inside); };
      if (from >= 0 && forEachWindowRow<kWindowColumns>(t, from, xa, xb, ya, yb, row)) continue;
    }
    const FragmentCounts counts = visibilityWideRows<Func, WriteDepth>(draw, t, tile, xa, xb, ya, yb, fb, record, id);
    covered += counts.covered;
    passed += counts.passed;
  }
  stats.fragmentsCovered += covered;
  stats.fragmentsPassed += passed;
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

// The perspective weights of `count` fragments of triangle t at pixels
// (x[k], y[k]), as structure of arrays, so that the varyings' sweeps read
// each one contiguously.
struct BatchWeights {
  double b0[kMaxTileSize], b1[kMaxTileSize], b2[kMaxTileSize], norm[kMaxTileSize];
};

SL_SIMD_CLONES
void batchWeights(const SetupTriangle& t, const int* x, const int* y, int count, BatchWeights& w) {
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
  for (int k = 0; k < count; ++k) {
    double edge[3];
    for (int i = 0; i < 3; ++i) edge[i] = stepX[i] * double(x[k]) + (stepY[i] * double(y[k]) + offset[i]);
    const PerspectiveWeights pw = perspectiveWeights(t, edge);
    w.b0[k] = pw.b[0];
    w.b1[k] = pw.b[1];
    w.b2[k] = pw.b[2];
    w.norm[k] = pw.norm;
  }
}

// The n varyings of the `count` weighted fragments as rows, one varying at a
// time: varying j of fragment k to rows[j * stride + k].
SL_SIMD_CLONES
void interpolateRows(const BatchWeights& w, const TriangleVaryings& triangleVaryings, int n, int count, float* rows,
                     int stride) {
  for (int j = 0; j < n; ++j) {
    const double v0 = triangleVaryings.vertex[0][j], v1 = triangleVaryings.vertex[1][j],
                 v2 = triangleVaryings.vertex[2][j];
    float* row = rows + size_t(j) * size_t(stride);
    for (int k = 0; k < count; ++k) row[k] = weightedVarying(w.b0[k], w.b1[k], w.b2[k], w.norm[k], v0, v1, v2);
  }
}

// Runs a draw's run shader on a run and writes the colors it returns.
// Zeroed first, as FragmentOut is, so that a target the shader leaves alone
// gets the same bytes either way. Cloned for the fill's and the writes'
// AVX2 stores (zdm2's camera pass 1.2 % fewer instructions).
SL_SIMD_CLONES
void shadeRun(const DrawCall& call, const FragmentRun& run, Framebuffer& fb) {
  const RenderState& state = call.state;
  const int targets = fb.colorTargetCount();
  const bool plainWrite = overwritesColor(state);
  glm::vec4 colors[kMaxColorTargets][kMaxTileSize];
  FragmentRunOut out;
  for (int target = 0; target < targets; ++target) {
    std::fill_n(colors[target], run.count, glm::vec4(0.0f));
    out.color[size_t(target)] = colors[target];
  }
  call.runShader(run, out);
  for (int target = 0; target < targets; ++target) {
    glm::vec4* plane = fb.color(target).data();
    const glm::vec4* color = colors[target];
    if (plainWrite) {
      for (int k = 0; k < run.count; ++k) plane[fb.pixelIndex(run.x[k], run.y[k])] = color[k];
      continue;
    }
    for (int k = 0; k < run.count; ++k) {
      glm::vec4& dst = plane[fb.pixelIndex(run.x[k], run.y[k])];
      dst = applyColorMask(state.colorMask, blend(state.blend, color[k], dst), dst);
    }
  }
}

// Shades the batch's fragments and writes their colors; empties it.
SL_SIMD_CLONES
void shadeBatch(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                ShadedBatch& batch, Framebuffer& fb) {
  const int count = batch.count;
  batch.count = 0;
  if (count == 0) return;
  const DrawCall& call = *draw.call;
  const int n = call.varyingCount;
  BatchWeights w;
  batchWeights(t, batch.x, batch.y, count, w);
  float varyings[ShadedBatch::kCapacity * kMaxVaryings];
  if (call.runShader) {
    interpolateRows(w, triangleVaryings, n, count, varyings, count);
    bool frontFacing[ShadedBatch::kCapacity];
    uint32_t primitiveId[ShadedBatch::kCapacity];
    std::fill_n(frontFacing, count, t.frontFacing);
    std::fill_n(primitiveId, count, t.primitiveId);
    shadeRun(call, {count, batch.x, batch.y, batch.depth, frontFacing, primitiveId, varyings, count}, fb);
    return;
  }
  for (int k = 0; k < count; ++k) {
    const PerspectiveWeights pw{{w.b0[k], w.b1[k], w.b2[k]}, w.norm[k]};
    interpolateVaryings(pw, triangleVaryings, n, varyings + size_t(k) * size_t(n));
  }
  const RenderState& state = call.state;
  const int targets = fb.colorTargetCount();
  const bool plainWrite = overwritesColor(state);
  for (int k = 0; k < count; ++k) {
    const FragmentIn in{batch.x[k], batch.y[k], batch.depth[k], t.frontFacing, t.primitiveId,
                        varyings + size_t(k) * size_t(n)};
    FragmentOut out;
    call.fragmentShader(in, out);  // cannot discard: shaderMayDiscard is false
    for (int target = 0; target < targets; ++target) {
      glm::vec4& dst = fb.color(target)[fb.pixelIndex(batch.x[k], batch.y[k])];
      const glm::vec4& color = out.color[size_t(target)];
      dst = plainWrite ? color : applyColorMask(state.colorMask, blend(state.blend, color, dst), dst);
    }
  }
}

template <CompareFunc Func, bool WriteDepth>
struct EarlyDepthLoop {
  static constexpr EarlyDepthSpanFn fn = earlyDepthSpan<Func, WriteDepth>;
};
template <CompareFunc Func, bool WriteDepth>
struct VisibilityLoop {
  static constexpr VisibilitySpanFn fn = visibilitySpan<Func, WriteDepth>;
};
using VisibilityBinFn = void (*)(const DrawExecution&, const PackedTriangle*, const uint32_t*, size_t, const TileRect&,
                                 Framebuffer&, RasterStats&, const VisibilityRecord&);
template <CompareFunc Func, bool WriteDepth>
struct VisibilityBinLoop {
  static constexpr VisibilityBinFn fn = visibilityBin<Func, WriteDepth>;
};
}  // namespace

bool runsShader(const DrawCall& call, const Framebuffer& fb) {
  // (A run shader cannot discard: Rasterizer::draw refuses it.)
  return (call.fragmentShader || call.runShader) && (call.shaderMayDiscard || fb.colorTargetCount() > 0);
}

void testVisibilityBin(const DrawExecution& draw, std::span<const PackedTriangle> triangles,
                       std::span<const uint32_t> entries, const TileRect& tile, Framebuffer& fb, RasterStats& stats,
                       const VisibilityRecord& record) {
  const DepthState& depth = draw.call->state.depth;
  const bool depthOn = depth.testEnabled && fb.hasDepth();
  const VisibilityBinFn test = depthOn ? spanLoopFor<VisibilityBinLoop>(depth.func, depth.writeMask)
                                       : VisibilityBinLoop<CompareFunc::Always, false>::fn;
  test(draw, triangles.data(), entries.data(), entries.size(), tile, fb, stats, record);
}

void rasterizeTriangle(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                       const TileRect& tile, Framebuffer& fb, RasterStats& stats, const VisibilityRecord* record,
                       TileDepthBounds* depthBounds) {
  const DrawCall& call = *draw.call;
  const bool shaded = runsShader(call, fb);
  const bool stencilOn = call.state.stencil.enabled && fb.hasStencil();
  const bool depthOn = call.state.depth.testEnabled && fb.hasDepth();
  const int xa = std::max(t.minX, tile.x0), xb = std::min(t.maxX, tile.x1 - 1);
  const int ya = std::max(t.minY, tile.y0), yb = std::min(t.maxY, tile.y1 - 1);
  if (drawsDepthOnly(call, fb)) {
    rasterizeDepthOnly(draw, t, tile, fb, stats);
    return;
  }
  // A shader-less stencil pass whose face always passes the stencil test
  // and wraps by constant steps (shadow volumes) takes its own loop.
  if (!shaded && stencilOn && depthOn && rasterizeWrappingStencil(draw, t, tile, depthBounds, fb, stats)) return;
  const bool shadedEarly = shaded && !call.shaderMayDiscard && fb.colorTargetCount() > 0 && !record;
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
    if (!shaded && stencilOn) {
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

bool shadesVisibleOnly(const DrawCall& call, const Framebuffer& fb) {
  const RenderState& state = call.state;
  const bool shaded = (call.fragmentShader || call.runShader) && fb.colorTargetCount() > 0;
  return shaded && overwritesColor(state) && !call.shaderMayDiscard && !(state.stencil.enabled && fb.hasStencil());
}

void shadeVisible(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                  const int32_t* x, const int32_t* y, int count, Framebuffer& fb) {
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

namespace {
// A triangle's won pixels into a run's arrays: their positions, depths,
// facing and primitive id, as sweeps that vectorise.
SL_SIMD_CLONES
void gatherRunFragments(const DrawExecution& draw, const SetupTriangle& t, const int32_t* __restrict x,
                        const int32_t* __restrict y, int count, int32_t* __restrict xs, int32_t* __restrict ys,
                        float* __restrict depth, bool* __restrict frontFacing, uint32_t* __restrict primitiveId) {
  for (int k = 0; k < count; ++k) {
    xs[k] = x[k];
    ys[k] = y[k];
    depth[k] = depthInRow(draw, t, rowDepth(t, y[k]), x[k]);
  }
  for (int k = 0; k < count; ++k) frontFacing[k] = t.frontFacing;
  for (int k = 0; k < count; ++k) primitiveId[k] = t.primitiveId;
}
}  // namespace

void VisibleRuns::add(const DrawExecution& draw, const SetupTriangle& t, const TriangleVaryings& triangleVaryings,
                      const int32_t* x, const int32_t* y, int count, Framebuffer& fb) {
  if (call_ != draw.call) flush(fb);
  for (int start = 0; start < count;) {
    if (count_ == kCapacity) flush(fb);
    call_ = draw.call;
    const int added = std::min(kCapacity - count_, count - start);
    int32_t* xs = x_ + count_;
    int32_t* ys = y_ + count_;
    gatherRunFragments(draw, t, x + start, y + start, added, xs, ys, depth_ + count_, frontFacing_ + count_,
                       primitiveId_ + count_);
    BatchWeights w;
    batchWeights(t, xs, ys, added, w);
    interpolateRows(w, triangleVaryings, draw.call->varyingCount, added, varyings_ + count_, kCapacity);
    count_ += added;
    start += added;
  }
}

void VisibleRuns::flush(Framebuffer& fb) {
  if (count_ > 0) shadeRun(*call_, {count_, x_, y_, depth_, frontFacing_, primitiveId_, varyings_, kCapacity}, fb);
  count_ = 0;
  call_ = nullptr;
}

}  // namespace sl::raster
