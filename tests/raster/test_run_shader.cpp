// Run shaders (rasterizer.h, RunShader): a draw may shade a span of
// fragments at a time instead of one. Each fragment must get exactly what a
// per-fragment shader computing the same expression gives it, whatever the
// path (spans with early tests, runs of one on the reference path), and the
// draw must reject what a run shader cannot do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <set>
#include <stdexcept>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 131, kH = 97, kVaryings = 5;

Geometry randomTriangles(int count, uint32_t seed) {
  std::mt19937 rng(seed);
  return test::randomTriangles(rng, count, {1.1f, 0.4f, 0.9f, -2.0f, 2.0f, kVaryings});
}

// The expression both shaders compute, from one fragment's inputs.
glm::vec4 shade(const float* v, int x, int y, float depth, bool frontFacing, uint32_t primitiveId) {
  return {v[0] * v[4] - depth, v[1] + 0.01f * float(x - 2 * y), frontFacing ? v[2] : -v[2],
          v[3] / (1.0f + float(primitiveId % 7))};
}

FragmentShader fragmentShader() {
  return [](const FragmentIn& in, FragmentOut& out) {
    out.color[0] = shade(in.varyings, in.x, in.y, in.depth, in.frontFacing, in.primitiveId);
    out.color[1] = glm::vec4(in.varyings[4], float(in.x), float(in.y), 1.0f);
    return true;
  };
}

RunShader runShader() {
  return [](const FragmentRun& run, FragmentRunOut& out) {
    for (int k = 0; k < run.count; ++k) {
      float v[kVaryings];
      for (int i = 0; i < kVaryings; ++i) v[i] = run.varying(i)[k];
      out.color[0][k] = shade(v, run.x[k], run.y[k], run.depth[k], run.frontFacings[k], run.primitiveIds[k]);
      out.color[1][k] = glm::vec4(v[4], float(run.x[k]), float(run.y[k]), 1.0f);
    }
  };
}

struct Result {
  std::vector<glm::vec4> color0, color1;
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
};

// Overlapping triangles, LEQUAL, then a stencil-tested, blended layer.
Result render(bool useRunShader, const RasterConfig& config) {
  Rasterizer rast(config);
  Framebuffer fb = makeFramebuffer(kW, kH, 2);
  clearAll(rast, fb, glm::vec4(0.25f), 1.0f, 0x10);
  RenderState opaque;
  opaque.depth = {true, CompareFunc::LessEqual, true, false};
  opaque.stencil.enabled = true;
  opaque.stencil.front.depthPass = opaque.stencil.back.depthPass = StencilOp::IncrWrap;
  RenderState layered;
  layered.depth = {true, CompareFunc::Less, false, false};
  layered.blend = BlendState::alpha();
  layered.colorMask = {true, true, false, true};
  layered.stencil.enabled = true;
  layered.stencil.front = layered.stencil.back = {CompareFunc::Equal, 0x11, 0xFF, 0xFF, StencilOp::Keep,
                                                  StencilOp::Keep, StencilOp::Invert};
  for (const auto& [state, seed] : {std::pair{opaque, 7u}, std::pair{layered, 8u}}) {
    DrawCall call = makeDraw(state, randomTriangles(300, seed), useRunShader ? nullptr : fragmentShader(), kVaryings);
    if (useRunShader) call.runShader = runShader();
    rast.draw(fb, std::move(call));
  }
  rast.finish();
  return {fb.color(0), fb.color(1), fb.depth(), fb.stencil()};
}

// Same size and the same bytes (an empty plane, a target the framebuffer
// does not have, has no data to compare: memcmp must not see its null).
template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameBytes(const Result& a, const Result& b) {
  EXPECT_TRUE(sameBytes(a.color0, b.color0)) << "target 0";
  EXPECT_TRUE(sameBytes(a.color1, b.color1)) << "target 1";
  EXPECT_TRUE(sameBytes(a.depth, b.depth)) << "depth";
  EXPECT_EQ(a.stencil, b.stencil) << "stencil";
}

TEST(RunShader, GivesEachFragmentWhatTheFragmentShaderGives) {
  const Result perFragment = render(false, RasterConfig{1, 16});
  // The scene must shade something, and its second layer must blend.
  size_t shaded = 0;
  for (const glm::vec4& c : perFragment.color1) shaded += c.a == 1.0f;
  ASSERT_GT(shaded, size_t(kW * kH / 2));
  for (const int tileSize : {8, 64}) {
    expectSameBytes(render(true, RasterConfig{2, tileSize}), perFragment);
    // The reference path shades runs of one.
    expectSameBytes(render(true, RasterConfig{1, tileSize, true}), perFragment);
  }
}

// Runs hold one tile's fragments, at most kMaxTileSize of them; an opaque
// draw is shaded visible-only (stage5_coverage.h): each pixel's last passing
// fragment once, and no fragment a later one covered, the pixels each
// triangle won gathered across triangles into runs, each triangle's row by
// row with columns increasing.
TEST(RunShader, RunsAreOneTilesFragmentsRowByRow) {
  constexpr int kTile = 16;
  Rasterizer rast(RasterConfig{1, kTile});
  Framebuffer fb = makeFramebuffer(kW, kH, 1);
  clearAll(rast, fb);
  RenderState state;
  state.depth = {true, CompareFunc::Less, true, false};
  DrawCall call = makeDraw(state, randomTriangles(50, 9), nullptr, kVaryings);
  int runs = 0, longest = 0, fragments = 0, multiRow = 0, multiTriangle = 0;
  bool ordered = true;
  std::vector<int> timesShaded(size_t(kW) * kH, 0);
  call.runShader = [&](const FragmentRun& run, FragmentRunOut& out) {
    ++runs;
    fragments += run.count;
    for (int k = 0; k < run.count; ++k) ++timesShaded[size_t(run.y[k]) * kW + size_t(run.x[k])];
    longest = std::max(longest, run.count);
    ordered = ordered && run.count >= 1 && run.stride >= run.count && out.color[1] == nullptr;
    std::set<uint32_t> finished;  // triangles whose fragments came before another's in this run
    for (int k = 0; k < run.count; ++k) {
      if (k > 0 && run.primitiveIds[k] == run.primitiveIds[k - 1]) {
        ordered = ordered && (run.y[k] > run.y[k - 1] || (run.y[k] == run.y[k - 1] && run.x[k] > run.x[k - 1]));
      } else if (k > 0) {
        finished.insert(run.primitiveIds[k - 1]);
        ordered = ordered && finished.count(run.primitiveIds[k]) == 0;
      }
      ordered = ordered && run.x[k] / kTile == run.x[0] / kTile && run.y[k] / kTile == run.y[0] / kTile;
      out.color[0][k] = glm::vec4(1.0f);
    }
    multiRow += run.y[run.count - 1] != run.y[0];
    multiTriangle += run.primitiveIds[run.count - 1] != run.primitiveIds[0];
  };
  rast.draw(fb, std::move(call));
  rast.finish();
  EXPECT_TRUE(ordered);
  EXPECT_GT(runs, 20);
  EXPECT_GT(multiRow, 10);
  EXPECT_GT(multiTriangle, 10);
  EXPECT_LE(longest, kTile * kTile);
  EXPECT_GT(longest, kTile);
  // Every pixel a fragment passed at is shaded exactly once (its color is the
  // shader's); the triangles overlap, so fewer fragments are shaded than pass.
  int written = 0;
  for (size_t p = 0; p < timesShaded.size(); ++p) {
    EXPECT_LE(timesShaded[p], 1) << "pixel " << p;
    written += fb.color(0)[p] == glm::vec4(1.0f);
  }
  EXPECT_EQ(fragments, written);
  EXPECT_LT(uint64_t(fragments), rast.stats().fragmentsPassed);
}

// A batch holds kMaxTileSize fragments: with 512-pixel tiles a full row
// fills it, so a large triangle is shaded in many runs, flushed as it goes,
// and still gets the per-fragment shader's bytes.
TEST(RunShader, FullBatchesFlushWithinATriangle) {
  constexpr int kWide = 600, kTall = 24;
  // Two triangles covering the framebuffer, varyings along x and y.
  Geometry quad;
  const glm::vec4 corners[4] = {{-1, -1, 0.2f, 1}, {1, -1, 0.4f, 1}, {1, 1, 0.6f, 1}, {-1, 1, 0.3f, 1}};
  for (const int c : {0, 1, 2, 0, 2, 3}) {
    quad.clip.push_back(corners[c]);
    std::array<float, kMaxVaryings> v{};
    for (int i = 0; i < kVaryings; ++i) v[size_t(i)] = corners[c].x * float(i + 1) - corners[c].y;
    quad.varyings.push_back(v);
  }
  auto render = [&](bool useRunShader, std::vector<int>* runCounts) {
    Rasterizer rast(RasterConfig{1, kMaxTileSize});
    Framebuffer fb = makeFramebuffer(kWide, kTall, 2);
    clearAll(rast, fb);
    RenderState state;
    state.depth = {true, CompareFunc::Less, true, false};
    DrawCall call = makeDraw(state, quad, useRunShader ? nullptr : fragmentShader(), kVaryings);
    if (useRunShader) {
      const RunShader shader = runShader();
      call.runShader = [shader, runCounts](const FragmentRun& run, FragmentRunOut& out) {
        runCounts->push_back(run.count);
        shader(run, out);
      };
    }
    rast.draw(fb, std::move(call));
    rast.finish();
    return Result{fb.color(0), fb.color(1), fb.depth(), fb.stencil()};
  };
  std::vector<int> runCounts;
  expectSameBytes(render(true, &runCounts), render(false, nullptr));
  ASSERT_FALSE(runCounts.empty());
  EXPECT_EQ(*std::max_element(runCounts.begin(), runCounts.end()), kMaxTileSize);
  // Each triangle covers at least half the first tile's 512 x 24 pixels.
  EXPECT_GT(runCounts.size(), size_t(2 * 12));
}

// Visible-only runs hold one draw's fragments: opaque run-shader draws with
// different shaders and varying counts, in one batch, interleaved in every
// tile, give the bytes of the reference path (which shades each fragment on
// its own), and no run holds two draws' fragments.
TEST(RunShader, RunsNeverMixDraws) {
  auto taggedShader = [](int draw, int varyings, std::vector<int>* runDraws) -> RunShader {
    return [draw, varyings, runDraws](const FragmentRun& run, FragmentRunOut& out) {
      if (runDraws) runDraws->push_back(draw);
      for (int k = 0; k < run.count; ++k) {
        const float last = run.varying(varyings - 1)[k];
        out.color[0][k] = glm::vec4(float(draw), run.varying(0)[k], last * float(draw + 1), run.depth[k]);
      }
    };
  };
  auto render = [&](const RasterConfig& config, std::vector<int>* runDraws) {
    Rasterizer rast(config);
    Framebuffer fb = makeFramebuffer(kW, kH, 1);
    clearAll(rast, fb, glm::vec4(0.5f));
    RenderState state;
    state.depth = {true, CompareFunc::LessEqual, true, false};
    for (int draw = 0; draw < 6; ++draw) {
      const int varyings = draw % 2 == 0 ? 2 : kVaryings;
      DrawCall call = makeDraw(state, randomTriangles(40, 100 + uint32_t(draw)), nullptr, varyings);
      call.runShader = taggedShader(draw, varyings, runDraws);
      rast.draw(fb, std::move(call));
    }
    rast.finish();
    return Result{fb.color(0), {}, fb.depth(), fb.stencil()};
  };
  std::vector<int> runDraws;
  const Result reference = render(RasterConfig{1, 16, true}, nullptr);
  expectSameBytes(render(RasterConfig{1, 16}, &runDraws), reference);
  expectSameBytes(render(RasterConfig{2, 64}, nullptr), reference);
  // Every draw was shaded in runs of its own, and runs of several draws came
  // one after another within tiles.
  std::set<int> drawsShaded(runDraws.begin(), runDraws.end());
  EXPECT_EQ(drawsShaded.size(), 6u);
  int changes = 0;
  for (size_t i = 1; i < runDraws.size(); ++i) changes += runDraws[i] != runDraws[i - 1];
  EXPECT_GT(changes, 20);
}

// A target the shader leaves alone is written with zeros, as FragmentOut's
// are: the same bytes on both paths.
TEST(RunShader, AnUnwrittenTargetGetsZeros) {
  for (const bool reference : {false, true}) {
    Rasterizer rast(RasterConfig{1, 16, reference});
    Framebuffer fb = makeFramebuffer(8, 8, 2);
    clearAll(rast, fb, glm::vec4(0.5f));
    DrawCall call = makeDraw(RenderState{}, Geometry{{{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}}, {}, {}, {}},
                             nullptr);
    call.runShader = [](const FragmentRun& run, FragmentRunOut& out) {
      for (int k = 0; k < run.count; ++k) out.color[0][k] = glm::vec4(1.0f);
    };
    rast.draw(fb, std::move(call));
    rast.finish();
    for (size_t i = 0; i < fb.color(1).size(); ++i) {
      ASSERT_EQ(fb.color(0)[i], glm::vec4(1.0f)) << "pixel " << i << (reference ? " (reference)" : "");
      ASSERT_EQ(fb.color(1)[i], glm::vec4(0.0f)) << "pixel " << i << (reference ? " (reference)" : "");
    }
  }
}

TEST(RunShader, DrawRejectsTwoShadersAndDiscard) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8, 1);
  DrawCall both = makeDraw(RenderState{}, randomTriangles(1, 1), constantColorShader(glm::vec4(1.0f)));
  both.runShader = runShader();
  EXPECT_THROW(rast.draw(fb, std::move(both)), std::invalid_argument);
  DrawCall discarding = makeDraw(RenderState{}, randomTriangles(1, 1), nullptr);
  discarding.runShader = runShader();
  discarding.shaderMayDiscard = true;
  EXPECT_THROW(rast.draw(fb, std::move(discarding)), std::invalid_argument);
}

}  // namespace
}  // namespace sl::raster::test
