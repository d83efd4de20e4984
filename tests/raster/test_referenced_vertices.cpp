// Stage 1 shades only the vertices an indexed draw names when it has fewer
// indices than vertices (a shadow volume's side draw names a few of the
// mesh's extruded vertices). The draw must give the bytes of the same
// triangles from a vertex array of just those vertices, and the shader must
// run once for each named vertex and for no other.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 97, kH = 71, kVaryings = 4, kTriangles = 60;
// More than one of stage 1's tasks of vertices, so that named vertices lie
// in several tasks and in blocks of their own.
constexpr uint32_t kSparseVertices = 10000;

struct Render {
  std::vector<glm::vec4> color;
  std::vector<float> depth;
};

Render render(DrawCall call, int threads) {
  Framebuffer fb = makeFramebuffer(kW, kH);
  Rasterizer rast(RasterConfig{threads, 16});
  clearAll(rast, fb, glm::vec4(0.25f), 1.0f);
  call.fragmentShader = varyingsToColorShader(kVaryings);
  rast.draw(fb, std::move(call));
  rast.finish();
  return {fb.color(0), fb.depth()};
}

// Each compact vertex k at a scattered place of a larger array whose other
// vertices are NaN, so that drawing any of them would show.
Geometry scattered(const Geometry& compact) {
  std::mt19937 rng(7);
  std::set<uint32_t> taken;
  while (taken.size() < compact.clip.size()) taken.insert(rng() % kSparseVertices);
  std::vector<uint32_t> places(taken.begin(), taken.end());
  std::shuffle(places.begin(), places.end(), rng);
  Geometry sparse;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  sparse.clip.assign(kSparseVertices, glm::vec4(nan));
  sparse.varyings.assign(kSparseVertices, {});
  for (size_t k = 0; k < compact.clip.size(); ++k) {
    sparse.clip[places[k]] = compact.clip[k];
    sparse.varyings[places[k]] = compact.varyings[k];
  }
  for (size_t k = 0; k < compact.clip.size(); ++k) sparse.indices.push_back(places[k]);
  return sparse;
}

// Depth-tested, so that the triangles' order and depths show in the bytes.
RenderState depthTested() {
  RenderState state;
  state.depth.testEnabled = true;
  return state;
}

Geometry compactTriangles() {
  std::mt19937 rng(11);
  return randomTriangles(rng, kTriangles, {1.0f, 0.4f, 0.8f, 0.0f, 1.0f, kVaryings});
}

// How many times the draw's vertex shader runs when it is drawn.
uint32_t shaderInvocations(DrawCall call) {
  auto invocations = std::make_shared<std::atomic<uint32_t>>(0);
  call.vertexShader = [shade = call.vertexShader, invocations](uint32_t i, VertexOut& out) {
    ++*invocations;
    shade(i, out);
  };
  render(std::move(call), 2);
  return invocations->load();
}

TEST(ReferencedVertices, SparseIndicesDrawAsTheirVerticesCompacted) {
  const Geometry compact = compactTriangles();
  const Geometry sparse = scattered(compact);
  ASSERT_LT(sparse.indices.size(), sparse.clip.size());
  for (const int threads : {1, 2}) {
    const Render expected = render(makeDraw(depthTested(), compact, nullptr, kVaryings), threads);
    const Render got = render(makeDraw(depthTested(), sparse, nullptr, kVaryings), threads);
    ASSERT_EQ(got.color.size(), expected.color.size());
    EXPECT_EQ(std::memcmp(got.color.data(), expected.color.data(), got.color.size() * sizeof(glm::vec4)), 0)
        << threads << " threads";
    EXPECT_EQ(std::memcmp(got.depth.data(), expected.depth.data(), got.depth.size() * sizeof(float)), 0)
        << threads << " threads";
  }
  // The drawing is not empty: the comparison compares triangles.
  const Render drawn = render(makeDraw(depthTested(), compact, nullptr, kVaryings), 1);
  EXPECT_GT(std::count_if(drawn.depth.begin(), drawn.depth.end(), [](float d) { return d < 1.0f; }), kW * kH / 10);
}

TEST(ReferencedVertices, OnlyNamedVerticesAreShaded) {
  const Geometry compact = compactTriangles();
  Geometry sparse = scattered(compact);
  // Each named vertex named twice: the second triangle list repeats the first.
  const std::vector<uint32_t> once = sparse.indices;
  sparse.indices.insert(sparse.indices.end(), once.begin(), once.end());
  ASSERT_LT(sparse.indices.size(), sparse.clip.size());
  EXPECT_EQ(shaderInvocations(makeDraw(depthTested(), sparse, nullptr, kVaryings)), uint32_t(compact.clip.size()));
  // With as many indices as vertices, every vertex is shaded.
  EXPECT_EQ(shaderInvocations(makeDraw(depthTested(), compact, nullptr, kVaryings)), uint32_t(compact.clip.size()));
}

}  // namespace
}  // namespace sl::raster::test
