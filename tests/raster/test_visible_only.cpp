// Visible-only shading (stage5_coverage.h): a tile runs the early tests of
// its opaque draws' triangles first and shades only the fragments that end
// visible. The result must be the bytes of shading every passing fragment as
// it passes (the reference path does), with the draws that must see the
// colors before them (blended, color-masked, discarding, stencil-tested) and
// depth-only draws among the opaque ones, for any tile size and thread
// count; and where triangles overlap it must shade fewer fragments.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <random>
#include <tuple>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 131, kH = 97, kVaryings = 4;

Geometry randomTriangles(uint32_t seed) {
  std::mt19937 rng(seed);
  return test::randomTriangles(rng, 120, {1.1f, 0.5f, 0.9f, 0.0f, 1.0f, kVaryings});
}

// Each fragment's colors from all of its inputs; `discardBelow` discards
// where the first varying is below it.
DrawCall draw(const RenderState& state, uint32_t seed, std::shared_ptr<std::atomic<int>> invocations,
              float discardBelow = -1.0f) {
  DrawCall call = makeDraw(state, randomTriangles(seed), nullptr, kVaryings);
  call.shaderMayDiscard = discardBelow >= 0.0f;
  call.fragmentShader = [invocations, discardBelow](const FragmentIn& in, FragmentOut& out) {
    ++*invocations;
    const float* v = in.varyings;
    if (v[0] < discardBelow) return false;
    out.color[0] = {v[0] * v[1] - in.depth, v[2] + 0.01f * float(in.x - 2 * in.y), in.frontFacing ? v[3] : -v[3],
                    float(in.primitiveId % 5)};
    out.color[1] = {v[0], float(in.x), float(in.y), v[1]};
    return true;
  };
  return call;
}

struct Result {
  std::vector<glm::vec4> color0, color1;
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
  RasterStats stats;
  int invocations = 0;
};

Result render(const RasterConfig& config) {
  Rasterizer rast(config);
  Framebuffer fb = makeFramebuffer(kW, kH, 2);
  clearAll(rast, fb, glm::vec4(0.25f), 1.0f, 0x3);
  auto invocations = std::make_shared<std::atomic<int>>(0);
  RenderState less;
  less.depth = {true, CompareFunc::Less, true, false};
  RenderState lessEqual = less;
  lessEqual.depth.func = CompareFunc::LessEqual;
  RenderState greaterNoWrite = less;
  greaterNoWrite.depth = {true, CompareFunc::Greater, false, false};
  RenderState noDepthTest;
  noDepthTest.depth.testEnabled = false;
  RenderState blended = less;
  blended.blend = BlendState::alpha();
  RenderState masked = less;
  masked.colorMask = {true, false, true, true};
  RenderState stencilTested = less;
  stencilTested.stencil.enabled = true;
  stencilTested.stencil.front = stencilTested.stencil.back = {CompareFunc::Equal, 0x3, 0xFF, 0xFF, StencilOp::Keep,
                                                              StencilOp::Keep, StencilOp::IncrWrap};

  rast.draw(fb, draw(less, 1, invocations));
  rast.draw(fb, draw(lessEqual, 2, invocations));
  // Depth only: moves the depth under triangles already recorded.
  DrawCall depthOnly = makeDraw(less, randomTriangles(3), nullptr);
  rast.draw(fb, std::move(depthOnly));
  rast.draw(fb, draw(less, 4, invocations));
  rast.draw(fb, draw(blended, 5, invocations));
  rast.draw(fb, draw(greaterNoWrite, 6, invocations));
  rast.draw(fb, draw(less, 7, invocations, 0.4f));
  rast.draw(fb, draw(noDepthTest, 8, invocations));
  rast.draw(fb, draw(less, 9, invocations));
  rast.draw(fb, draw(masked, 10, invocations));
  rast.draw(fb, draw(stencilTested, 11, invocations));
  rast.draw(fb, draw(lessEqual, 12, invocations));
  rast.finish();
  return {fb.color(0), fb.color(1), fb.depth(), fb.stencil(), rast.stats(), invocations->load()};
}

const Result& everyFragment() {
  static const Result result = render(RasterConfig{1, 16, true});
  return result;
}

using Config = std::tuple<int, int>;  // threads, tile size
class VisibleOnly : public ::testing::TestWithParam<Config> {};

TEST_P(VisibleOnly, GivesTheBytesOfShadingEveryFragment) {
  const auto [threads, tileSize] = GetParam();
  const Result& ref = everyFragment();
  // The scene must overlap and shade.
  ASSERT_GT(ref.stats.fragmentsPassed, uint64_t(2 * kW * kH));
  const Result fast = render(RasterConfig{threads, tileSize});
  EXPECT_EQ(std::memcmp(fast.color0.data(), ref.color0.data(), ref.color0.size() * sizeof(glm::vec4)), 0) << "target 0";
  EXPECT_EQ(std::memcmp(fast.color1.data(), ref.color1.data(), ref.color1.size() * sizeof(glm::vec4)), 0) << "target 1";
  EXPECT_EQ(std::memcmp(fast.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0) << "depth";
  EXPECT_EQ(fast.stencil, ref.stencil) << "stencil";
  EXPECT_EQ(fast.stats.fragmentsCovered, ref.stats.fragmentsCovered);
  EXPECT_EQ(fast.stats.fragmentsPassed, ref.stats.fragmentsPassed);
  EXPECT_EQ(fast.stats.stencilWrites, ref.stats.stencilWrites);
  // The fragments that later ones covered were not shaded.
  EXPECT_LT(fast.invocations, ref.invocations * 9 / 10);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndTiles, VisibleOnly,
                         ::testing::Values(Config{1, 8}, Config{2, 16}, Config{3, 64}, Config{2, 512}),
                         [](const auto& info) {
                           return "threads" + std::to_string(std::get<0>(info.param)) + "_tile" +
                                  std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace sl::raster::test
