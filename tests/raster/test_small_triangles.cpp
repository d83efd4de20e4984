// Small triangles (stage5_spans.h): a triangle at most kNarrowColumns wide
// in a tile has its rows tested as one vector of 64-bit edge values, one at
// most kWindowColumns wide as one vector of 32-bit values when its edge
// values over the window fit in 32 bits, and the others as spans. Every way
// must give the bytes and counts of the per-pixel reference path, in the
// depth-only pass and in visible-only shading: for small triangles of every
// width at every place in a tile (the window moves left at a tile's right
// edge, and a tile narrower than the window has none), cut by a viewport's
// sides, and for tall slivers whose long edges take their values past 32
// bits.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <tuple>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 75, kH = 6000, kVaryings = 4;

// A triangle's image-space corners, each with a random depth and varyings.
void addTriangle(Geometry& g, const double (&corners)[3][2], std::mt19937& rng) {
  std::uniform_real_distribution<double> depth(-0.9, 0.9), value(0.0, 1.0);
  for (const auto& c : corners) {
    g.clip.push_back(clipFromImage(c[0], c[1], depth(rng), kW, kH));
    std::array<float, kMaxVaryings> v{};
    for (int i = 0; i < kVaryings; ++i) v[size_t(i)] = float(value(rng));
    g.varyings.push_back(v);
  }
}

// Small triangles of one to eleven columns over the top rows of the target.
Geometry smallTriangles(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2.0, kW + 2.0), y(-2.0, 120.0), extent(0.3, 11.0), value(0.0, 1.0);
  Geometry g;
  for (int t = 0; t < 1500; ++t) {
    const double x0 = x(rng), y0 = y(rng), width = extent(rng), height = extent(rng);
    addTriangle(g, {{x0, y0}, {x0 + width, y0 + height * value(rng)}, {x0 + width * value(rng), y0 + height}}, rng);
  }
  return g;
}

// Slivers two to nine columns wide and up to the target's height, one
// vertex at the bottom: an edge 6000 rows long steps its value by
// 6000 * 256 * 256 (3.9e8) per column, so a window of 8 columns spans more
// than 2^31 where the sliver is long, and less where its end is short.
Geometry slivers(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.0, kW - 10.0), width(1.5, 9.0), top(0.0, 5800.0), value(0.0, 1.0);
  Geometry g;
  for (int t = 0; t < 40; ++t) {
    const double x0 = x(rng), w = width(rng), y0 = top(rng);
    addTriangle(g, {{x0, y0}, {x0 + w * value(rng), double(kH)}, {x0 + w, y0 + 3.0 * value(rng)}}, rng);
  }
  return g;
}

struct Result {
  std::vector<float> depth;
  std::vector<glm::vec4> color;
  RasterStats stats;
};

// Both orientations are drawn: culling is off.
Result render(const RasterConfig& config, bool shaded) {
  Rasterizer rast(config);
  Framebuffer fb = makeFramebuffer(kW, kH, shaded ? 1 : 0);
  clearAll(rast, fb, glm::vec4(0.25f), 1.0f);
  RenderState less;
  less.depth = {true, CompareFunc::Less, true, false};
  // A viewport narrower than the target: triangles past its sides are cut
  // by their bounds, not by their edges.
  RenderState lessEqual = less;
  lessEqual.depth.func = CompareFunc::LessEqual;
  lessEqual.viewport = {13, 0, 40, kH};
  const FragmentShader shader = shaded ? varyingsToColorShader(kVaryings) : FragmentShader{};
  rast.draw(fb, makeDraw(less, smallTriangles(1), shader, kVaryings));
  rast.draw(fb, makeDraw(less, slivers(2), shader, kVaryings));
  rast.draw(fb, makeDraw(lessEqual, smallTriangles(3), shader, kVaryings));
  rast.draw(fb, makeDraw(less, slivers(4), shader, kVaryings));
  rast.finish();
  return {fb.depth(), shaded ? fb.color(0) : std::vector<glm::vec4>{}, rast.stats()};
}

using Config = std::tuple<bool, int>;  // shaded, tile size
class SmallTriangles : public ::testing::TestWithParam<Config> {};

TEST_P(SmallTriangles, GiveTheReferencePathsBytes) {
  const auto [shaded, tileSize] = GetParam();
  const Result ref = render(RasterConfig{2, tileSize, true}, shaded);
  // The scene must draw many fragments, and overlap.
  ASSERT_GT(ref.stats.fragmentsCovered, 100000u);
  ASSERT_LT(ref.stats.fragmentsPassed, ref.stats.fragmentsCovered);
  const Result fast = render(RasterConfig{2, tileSize}, shaded);
  EXPECT_EQ(std::memcmp(fast.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0) << "depth";
  if (shaded) {
    EXPECT_EQ(std::memcmp(fast.color.data(), ref.color.data(), ref.color.size() * sizeof(glm::vec4)), 0) << "color";
  }
  EXPECT_EQ(fast.stats.fragmentsCovered, ref.stats.fragmentsCovered);
  EXPECT_EQ(fast.stats.fragmentsPassed, ref.stats.fragmentsPassed);
}

INSTANTIATE_TEST_SUITE_P(PassesAndTiles, SmallTriangles,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(8, 16, 64)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "shaded" : "depthOnly") + "_tile" +
                                  std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace sl::raster::test
