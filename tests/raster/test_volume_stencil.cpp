// Shadow volumes' stencil passes on the fast path (stage5_coverage.cpp):
// thin slivers walked row by row without a division per row, and the tile's
// depth bounds, by which a triangle whose fragments all pass or all fail
// the depth test takes one stencil step everywhere. The result must be the
// reference path's bytes and counters, for volumes in front of the scene,
// behind it and through it; z-fail and z-pass; partial write masks and
// steps other than one; a depth-writing draw between stencil draws (the
// bounds must be found again) and a wrapping draw that writes depth itself;
// on a framebuffer whose last tiles are narrower than a stencil window.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <tuple>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 200, kH = 150;  // 200 = 3 * 64 + 8: narrow last tiles

// Long thin triangles like the sides of shadow volumes: one long edge in a
// random direction, the third corner a fraction of a pixel to a few pixels
// off it, corners at NDC depths in [zLow, zHigh], in random winding (both
// faces).
Geometry slivers(std::mt19937& rng, int count, float zLow, float zHigh) {
  std::uniform_real_distribution<float> position(-1.1f, 1.1f), angle(0.0f, 6.2831853f), length(0.2f, 2.2f),
      along(0.0f, 1.0f), width(0.002f, 0.05f), depth(zLow, zHigh);
  Geometry g;
  for (int i = 0; i < count; ++i) {
    const float x0 = position(rng), y0 = position(rng), a = angle(rng), l = length(rng);
    const float dx = std::cos(a), dy = std::sin(a);
    const float f = along(rng) * l, w = width(rng);
    glm::vec4 corners[3] = {{x0, y0, depth(rng), 1.0f},
                            {x0 + dx * l, y0 + dy * l, depth(rng), 1.0f},
                            {x0 + dx * f - dy * w, y0 + dy * f + dx * w, depth(rng), 1.0f}};
    if (along(rng) < 0.5f) std::swap(corners[1], corners[2]);
    for (const glm::vec4& c : corners) g.clip.push_back(c);
  }
  return g;
}

// Volumes in front of the occluders (all pass where they are), behind them
// (all fail), and through them.
Geometry volumes(uint32_t seed) {
  std::mt19937 rng(seed);
  Geometry g = slivers(rng, 150, -0.99f, -0.7f);
  for (const Geometry& more : {slivers(rng, 150, 0.7f, 0.99f), slivers(rng, 150, -0.9f, 0.9f)})
    g.clip.insert(g.clip.end(), more.clip.begin(), more.clip.end());
  return g;
}

RenderState occluderState() {
  RenderState state;
  state.depth = {true, CompareFunc::Less, true, false};
  return state;
}

RenderState volumeState(CompareFunc depthFunc, bool zFail, uint8_t writeMask, uint8_t opValue) {
  RenderState state;
  state.depth = {true, depthFunc, false, false};
  state.stencil.enabled = true;
  StencilFace front, back;
  front.writeMask = back.writeMask = writeMask;
  front.opValue = back.opValue = opValue;
  (zFail ? back.depthFail : front.depthPass) = StencilOp::IncrWrap;
  (zFail ? front.depthFail : back.depthPass) = StencilOp::DecrWrap;
  state.stencil.front = front;
  state.stencil.back = back;
  return state;
}

struct Result {
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
  RasterStats stats;
};

Result render(const RasterConfig& config) {
  Rasterizer rast(config);
  Framebuffer fb = makeFramebuffer(kW, kH, 0);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 0x80);
  std::mt19937 rng(7);
  auto occluders = [&] { return randomTriangles(rng, 40, {1.0f, 0.5f, 0.5f, 0.0f, 1.0f, 0}); };
  rast.draw(fb, makeDraw(occluderState(), occluders(), nullptr));
  rast.draw(fb, makeDraw(volumeState(CompareFunc::Less, true, 0xFF, 1), volumes(1), nullptr));
  rast.draw(fb, makeDraw(volumeState(CompareFunc::LessEqual, false, 0x3F, 3), volumes(2), nullptr));
  // New depths: the tiles' bounds change.
  rast.draw(fb, makeDraw(occluderState(), occluders(), nullptr));
  rast.draw(fb, makeDraw(volumeState(CompareFunc::Greater, true, 0xF0, 1), volumes(3), nullptr));
  rast.draw(fb, makeDraw(volumeState(CompareFunc::GreaterEqual, false, 0xFF, 2), volumes(4), nullptr));
  // A wrapping draw that writes depth, then one that tests against it.
  RenderState writing = volumeState(CompareFunc::Less, true, 0xFF, 1);
  writing.depth.writeMask = true;
  rast.draw(fb, makeDraw(writing, volumes(5), nullptr));
  rast.draw(fb, makeDraw(volumeState(CompareFunc::Less, true, 0xFF, 1), volumes(6), nullptr));
  rast.finish();
  return {fb.depth(), fb.stencil(), rast.stats()};
}

const Result& reference() {
  static const Result result = render(RasterConfig{1, 16, true});
  return result;
}

using Config = std::tuple<int, int>;  // threads, tile size
class VolumeStencil : public ::testing::TestWithParam<Config> {};

TEST_P(VolumeStencil, GivesTheReferencePathsBytesAndCounts) {
  const auto [threads, tileSize] = GetParam();
  const Result& ref = reference();
  // The volumes must cover a lot, pass and fail, and change the stencil.
  ASSERT_GT(ref.stats.fragmentsCovered, uint64_t(4 * kW * kH));
  ASSERT_GT(ref.stats.fragmentsPassed, ref.stats.fragmentsCovered / 10);
  ASSERT_LT(ref.stats.fragmentsPassed, ref.stats.fragmentsCovered * 9 / 10);
  ASSERT_GT(ref.stats.stencilWrites, ref.stats.fragmentsCovered / 10);
  const Result fast = render(RasterConfig{threads, tileSize});
  EXPECT_EQ(fast.stencil, ref.stencil) << "stencil";
  EXPECT_EQ(std::memcmp(fast.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0) << "depth";
  EXPECT_EQ(fast.stats.fragmentsCovered, ref.stats.fragmentsCovered);
  EXPECT_EQ(fast.stats.fragmentsPassed, ref.stats.fragmentsPassed);
  EXPECT_EQ(fast.stats.stencilWrites, ref.stats.stencilWrites);
}

// Edges of small-integer slopes through pixel centres and corners: rows
// where an edge passes exactly through a centre, and where the walk's
// remainder reaches its divisor exactly, so that its carry decides.
// (Power-of-two sides, so that the vertices land on the grid exactly.)
constexpr int kSlopesW = 256, kSlopesH = 128;
Result renderExactSlopes(const RasterConfig& config) {
  Rasterizer rast(config);
  Framebuffer fb = makeFramebuffer(kSlopesW, kSlopesH, 0);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 0);
  std::vector<FixedPoint> vertices;
  std::vector<uint32_t> indices;
  int x = 2, y = 2;
  auto addTriangle = [&](int p, int q, int64_t sub, bool below) {
    const int64_t length = 6 * kFx;  // the long edge spans 6 * q rows
    const FixedPoint a{x * kFx + sub, y * kFx + sub};
    const FixedPoint b{a.x + p * length, a.y + q * length};
    // The long edge is the triangle's right edge, or its left one.
    const FixedPoint c{a.x + (below ? 0 : p * length), a.y + (below ? q * length : 0)};
    const auto base = uint32_t(vertices.size());
    vertices.insert(vertices.end(), {a, b, c});
    indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 1});
    x += 9;
    if (x + 5 * 6 > kSlopesW) {
      x = 2;
      y = (y + 7) % (kSlopesH - 5 * 6);
    }
  };
  for (int p = 1; p <= 5; ++p)
    for (int q = 1; q <= 5; ++q)
      for (const int64_t sub : {int64_t(0), kFx / 2, int64_t(37)})
        for (const bool below : {false, true}) addTriangle(p, q, sub, below);
  RenderState state;
  state.depth = {true, CompareFunc::Always, false, false};
  state.stencil.enabled = true;
  state.stencil.front.depthPass = StencilOp::IncrWrap;
  state.stencil.back.depthPass = StencilOp::IncrWrap;
  state.stencil.back.opValue = 16;
  drawFixedMesh(rast, fb, state, vertices, indices);
  return {fb.depth(), fb.stencil(), rast.stats()};
}

TEST_P(VolumeStencil, WalksExactSlopesLikeTheReferencePath) {
  const auto [threads, tileSize] = GetParam();
  static const Result ref = renderExactSlopes(RasterConfig{1, 16, true});
  ASSERT_GT(ref.stats.fragmentsCovered, uint64_t(kSlopesW * kSlopesH / 4));
  const Result fast = renderExactSlopes(RasterConfig{threads, tileSize});
  EXPECT_EQ(fast.stencil, ref.stencil);
  EXPECT_EQ(fast.stats.fragmentsCovered, ref.stats.fragmentsCovered);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndTiles, VolumeStencil,
                         ::testing::Values(Config{1, 8}, Config{2, 16}, Config{1, 24}, Config{3, 64},
                                           Config{2, 512}),
                         [](const auto& info) {
                           return "threads" + std::to_string(std::get<0>(info.param)) + "_tile" +
                                  std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace sl::raster::test
