// Determinism: the same draws give byte-identical depth, stencil and color
// planes (and identical statistics) for every thread count and tile size
// (rasterizer.h: tiles process their triangles in submission order).
//
// The scene is order-sensitive on purpose: thousands of overlapping
// triangles with LEQUAL depth, wrapping stencil increments and decrements by
// facing, alpha and additive blending (non-commutative in float), polygon
// offset, culling, discard, perspective-correct varyings, near/far clipping,
// on a framebuffer whose sides are not multiples of any tile size.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 203, kH = 157;

struct SceneDraw {
  RenderState state;
  Geometry geometry;
  bool discard = false;
  bool depthOnly = false;
  bool runShader = false;  // shaded a run at a time (RunShader)
};

std::vector<SceneDraw> buildScene() {
  std::mt19937 rng(2024);
  auto randomTriangles = [&](int count) {
    return test::randomTriangles(rng, count, {1.3f, 0.3f, 1.2f, 0.0f, 1.0f, 4});
  };

  std::vector<SceneDraw> draws(6);
  // 1: opaque, LEQUAL, stencil counts by facing.
  draws[0].state.depth = {true, CompareFunc::LessEqual, true, false};
  draws[0].state.stencil.enabled = true;
  draws[0].state.stencil.front.depthPass = StencilOp::IncrWrap;
  draws[0].state.stencil.front.depthFail = StencilOp::Invert;
  draws[0].state.stencil.back.depthPass = StencilOp::DecrWrap;
  draws[0].state.stencil.back.depthFail = StencilOp::Incr;
  draws[0].geometry = randomTriangles(1200);
  // 2: alpha blending, LESS without depth writes, stencil-tested.
  draws[1].state.depth = {true, CompareFunc::Less, false, false};
  draws[1].state.blend = BlendState::alpha();
  draws[1].state.stencil.enabled = true;
  draws[1].state.stencil.front = {CompareFunc::NotEqual, 3, 0x07, 0xFF, StencilOp::Keep, StencilOp::Decr, StencilOp::IncrWrap};
  draws[1].state.stencil.back = {CompareFunc::Greater, 0x80, 0xFF, 0x0F, StencilOp::Invert, StencilOp::Keep, StencilOp::Replace};
  draws[1].geometry = randomTriangles(1000);
  // 3: additive, back faces culled, polygon offset, depth clamp.
  draws[2].state.depth = {true, CompareFunc::LessEqual, true, true};
  draws[2].state.blend = BlendState::additive();
  draws[2].state.cull.enabled = true;
  draws[2].state.polygonOffset = {true, 1.5f, 3.0f};
  draws[2].geometry = randomTriangles(600);
  // 4: discard by primitive id and pixel, late tests, color mask.
  draws[3].state.depth = {true, CompareFunc::GreaterEqual, true, false};
  draws[3].state.colorMask = {true, false, true, true};
  draws[3].state.blend = BlendState::alpha();
  draws[3].discard = true;
  draws[3].geometry = randomTriangles(400);
  // 5 and 6: depth only (no shader), as a shadow-map pass: the fast path's
  // specialised loop, with LESS and with GREATER_EQUAL and clamp.
  draws[4].state.depth = {true, CompareFunc::Less, true, false};
  draws[4].depthOnly = true;
  draws[4].geometry = randomTriangles(500);
  draws[5].state.depth = {true, CompareFunc::GreaterEqual, true, true};
  draws[5].depthOnly = true;
  draws[5].geometry = randomTriangles(300);
  // 7 and 8: stencil without a shader, as shadow volumes' stencil pass (the
  // fast path's stencil span loop): z-fail with separate faces, depth writes
  // off and depth clamp; then a stencil-tested pass that writes depth.
  draws.resize(8);
  draws[6].state.depth = {true, CompareFunc::Less, false, true};
  draws[6].state.stencil.enabled = true;
  draws[6].state.stencil.back.depthFail = StencilOp::IncrWrap;
  draws[6].state.stencil.front.depthFail = StencilOp::DecrWrap;
  draws[6].depthOnly = true;
  draws[6].geometry = randomTriangles(500);
  draws[7].state.depth = {true, CompareFunc::LessEqual, true, false};
  draws[7].state.stencil.enabled = true;
  draws[7].state.stencil.front = {CompareFunc::Less, 0x41, 0x7F, 0xF0, StencilOp::Invert, StencilOp::Decr, StencilOp::Replace};
  draws[7].state.stencil.back = {CompareFunc::NotEqual, 0x40, 0xFF, 0xFF, StencilOp::Incr, StencilOp::Zero, StencilOp::IncrWrap};
  draws[7].depthOnly = true;
  draws[7].geometry = randomTriangles(300);
  // 9 and 10: the other instantiations of the branch-free span loops: a
  // depth-only test without depth writes, and a wrapping stencil (ALWAYS,
  // INCR_WRAP on pass, DECR_WRAP on fail) that writes depth.
  draws.resize(10);
  draws[8].state.depth = {true, CompareFunc::Greater, false, false};
  draws[8].depthOnly = true;
  draws[8].geometry = randomTriangles(300);
  draws[9].state.depth = {true, CompareFunc::Less, true, false};
  draws[9].state.stencil.enabled = true;
  for (StencilFace* face : {&draws[9].state.stencil.front, &draws[9].state.stencil.back}) {
    face->depthPass = StencilOp::IncrWrap;
    face->depthFail = StencilOp::DecrWrap;
  }
  draws[9].depthOnly = true;
  draws[9].geometry = randomTriangles(300);
  // 11 and 12: run shaders, shaded a span at a time on the fast path and a
  // fragment at a time on the reference path: stencil-tested with alpha
  // blending, then opaque LEQUAL (the plain color write).
  draws.resize(12);
  draws[10].state = draws[1].state;
  draws[10].runShader = true;
  draws[10].geometry = randomTriangles(400);
  draws[11].state.depth = {true, CompareFunc::LessEqual, true, false};
  draws[11].runShader = true;
  draws[11].geometry = randomTriangles(400);
  // 13 on: shaded draws without the stencil test, one per early depth loop
  // (every depth function with and without depth writes, and no depth
  // test), alternately run-shaded and shaded a fragment at a time.
  const CompareFunc funcs[] = {CompareFunc::Never,   CompareFunc::Less,     CompareFunc::Equal,
                               CompareFunc::LessEqual, CompareFunc::Greater, CompareFunc::NotEqual,
                               CompareFunc::GreaterEqual, CompareFunc::Always};
  for (const CompareFunc func : funcs) {
    for (const bool write : {false, true}) {
      SceneDraw& d = draws.emplace_back();
      d.state.depth = {true, func, write, false};
      d.runShader = draws.size() % 2 == 0;
      d.geometry = randomTriangles(60);
    }
  }
  for (const bool run : {false, true}) {
    SceneDraw& d = draws.emplace_back();
    d.state.depth = {false, CompareFunc::Less, true, false};  // no test: nothing is written
    d.state.blend = BlendState::additive();
    d.runShader = run;
    d.geometry = randomTriangles(60);
  }
  return draws;
}

struct Planes {
  std::vector<float> depth;
  std::vector<uint8_t> stencil;
  std::vector<glm::vec4> color;
  RasterStats stats;
};

Planes render(int threads, int tileSize, bool referencePath = false) {
  static const std::vector<SceneDraw> scene = buildScene();
  Rasterizer rast(RasterConfig{threads, tileSize, referencePath});
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb, glm::vec4(0.1f, 0.2f, 0.3f, 0.5f), 1.0f, 0x40);
  for (const SceneDraw& d : scene) {
    FragmentShader shader;
    if (d.discard) {
      shader = [](const FragmentIn& in, FragmentOut& out) {
        out.color[0] = glm::vec4(in.varyings[0], in.varyings[1], in.varyings[2], in.varyings[3]);
        return (in.primitiveId + uint32_t(in.x) + 2 * uint32_t(in.y)) % 5 != 0;
      };
    } else {
      shader = [](const FragmentIn& in, FragmentOut& out) {
        out.color[0] = glm::vec4(in.varyings[0], in.varyings[1] * in.depth, in.varyings[2],
                                 in.frontFacing ? in.varyings[3] : 0.5f * in.varyings[3]);
        return true;
      };
    }
    if (d.depthOnly || d.runShader) shader = nullptr;
    DrawCall call = makeDraw(d.state, d.geometry, std::move(shader), 4);
    call.shaderMayDiscard = d.discard;
    if (d.runShader) {
      call.runShader = [](const FragmentRun& run, FragmentRunOut& out) {
        for (int k = 0; k < run.count; ++k) {
          const float v3 = run.varying(3)[k];
          out.color[0][k] = glm::vec4(run.varying(0)[k], run.varying(1)[k] * run.depth[k],
                                      run.varying(2)[k] + 0.001f * float(run.x[k] - run.y[k]),
                                      run.frontFacings[k] ? v3 : 0.5f * v3);
        }
      };
    }
    rast.draw(fb, std::move(call));
  }
  rast.finish();
  return {fb.depth(), fb.stencil(), fb.color(0), rast.stats()};
}

const Planes& reference() {
  static const Planes planes = render(1, kDefaultTileSize);
  return planes;
}

using Config = std::tuple<int, int>;  // threads, tile size
class Determinism : public ::testing::TestWithParam<Config> {};

TEST_P(Determinism, ByteIdenticalToSingleThread) {
  const auto [threads, tileSize] = GetParam();
  const Planes& ref = reference();
  // The scene must exercise what it claims to.
  ASSERT_GT(ref.stats.fragmentsCovered, 100000u);
  ASSERT_GT(ref.stats.trianglesCulled, 0u);
  ASSERT_GT(ref.stats.trianglesClippedAway + ref.stats.trianglesRasterized, ref.stats.trianglesSubmitted / 2);

  const Planes p = render(threads, tileSize);
  EXPECT_EQ(std::memcmp(p.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0) << "depth";
  EXPECT_EQ(std::memcmp(p.stencil.data(), ref.stencil.data(), ref.stencil.size()), 0) << "stencil";
  EXPECT_EQ(std::memcmp(p.color.data(), ref.color.data(), ref.color.size() * sizeof(glm::vec4)), 0) << "color";
  EXPECT_EQ(p.stats.trianglesSubmitted, ref.stats.trianglesSubmitted);
  EXPECT_EQ(p.stats.trianglesClippedAway, ref.stats.trianglesClippedAway);
  EXPECT_EQ(p.stats.trianglesCulled, ref.stats.trianglesCulled);
  EXPECT_EQ(p.stats.trianglesDegenerate, ref.stats.trianglesDegenerate);
  EXPECT_EQ(p.stats.trianglesRasterized, ref.stats.trianglesRasterized);
  EXPECT_EQ(p.stats.fragmentsCovered, ref.stats.fragmentsCovered);
  EXPECT_EQ(p.stats.fragmentsPassed, ref.stats.fragmentsPassed);
  EXPECT_EQ(p.stats.stencilWrites, ref.stats.stencilWrites);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndTiles, Determinism,
                         ::testing::Combine(::testing::Values(1, 2, 3, 8), ::testing::Values(8, 16, 64, 256)),
                         [](const auto& info) {
                           return "threads" + std::to_string(std::get<0>(info.param)) + "_tile" +
                                  std::to_string(std::get<1>(info.param));
                         });

// The per-pixel reference rasterization and the fast path (covered spans,
// depth-only loop) give the same bytes and statistics (STYLE.md habit 7).
TEST(ReferencePath, FastPathMatchesReferenceBitForBit) {
  const Planes& fast = reference();
  for (const int tileSize : {8, 64}) {
    const Planes ref = render(2, tileSize, true);
    EXPECT_EQ(std::memcmp(fast.depth.data(), ref.depth.data(), ref.depth.size() * sizeof(float)), 0) << "depth";
    EXPECT_EQ(std::memcmp(fast.stencil.data(), ref.stencil.data(), ref.stencil.size()), 0) << "stencil";
    EXPECT_EQ(std::memcmp(fast.color.data(), ref.color.data(), ref.color.size() * sizeof(glm::vec4)), 0) << "color";
    EXPECT_EQ(fast.stats.fragmentsCovered, ref.stats.fragmentsCovered);
    EXPECT_EQ(fast.stats.fragmentsPassed, ref.stats.fragmentsPassed);
    EXPECT_EQ(fast.stats.stencilWrites, ref.stats.stencilWrites);
  }
}

// Rendering twice with the same rasterizer and configuration is identical too.
TEST(DeterminismRepeat, RenderingTwiceIsIdentical) {
  const Planes a = render(2, 16), b = render(2, 16);
  EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.stencil.data(), b.stencil.data(), a.stencil.size()), 0);
  EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4)), 0);
}

}  // namespace
}  // namespace sl::raster::test
