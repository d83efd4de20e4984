// Face culling (GL 4.5 §14.6.1, eq. 14.8: facing from the sign of the window
// area, y up; glFrontFace, glCullFace) and the rasterizer's statistics where
// their meaning is unambiguous.
#include <gtest/gtest.h>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 32, kH = 16;

// A counter-clockwise triangle (in window coordinates) on the left, a
// clockwise one on the right.
struct Scene {
  std::array<FixedPoint, 3> ccw = {fx(1, 0, 1, 0), fx(15, 0, 3, 0), fx(3, 0, 15, 0)};
  std::array<FixedPoint, 3> cw = {fx(17, 0, 2, 0), fx(31, 0, 1, 0), fx(29, 0, 15, 0)};
  Scene() {
    orient(ccw, true);
    orient(cw, false);
  }
  std::vector<glm::vec4> clip() const {
    std::vector<glm::vec4> v;
    for (const auto& t : {ccw, cw})
      for (const FixedPoint& p : t) v.push_back(clipFromFixed(p, kW, kH));
    return v;
  }
  std::vector<uint8_t> expected(bool ccwDrawn, bool cwDrawn) const {
    std::vector<uint8_t> e(kW * kH, 0);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (ccwDrawn && coversTopLeft(ccw, x, y)) e[y * kW + x] = 1;
        if (cwDrawn && coversTopLeft(cw, x, y)) e[y * kW + x] = 1;
      }
    return e;
  }
  static uint64_t count(const std::vector<uint8_t>& e) {
    uint64_t n = 0;
    for (uint8_t v : e) n += v;
    return n;
  }
};

struct CullCase {
  bool enabled;
  CullFace face;
  FrontFace frontFace;
  bool ccwDrawn, cwDrawn;
  const char* label;
};

class Culling : public ::testing::TestWithParam<CullCase> {};

TEST_P(Culling, DrawsExactlyTheUnculledFacing) {
  const CullCase c = GetParam();
  const Scene scene;
  ASSERT_GT(windowArea2(scene.clip()[0], scene.clip()[1], scene.clip()[2]), 0.0);
  ASSERT_LT(windowArea2(scene.clip()[3], scene.clip()[4], scene.clip()[5]), 0.0);
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb);
  RenderState s;
  s.cull = {c.enabled, c.face, c.frontFace};
  s.stencil.enabled = true;
  s.stencil.front.ref = s.stencil.back.ref = 1;
  s.stencil.front.depthPass = s.stencil.back.depthPass = StencilOp::Replace;
  rast.resetStats();
  drawTriangles(rast, fb, s, scene.clip());
  const std::vector<uint8_t> expected = scene.expected(c.ccwDrawn, c.cwDrawn);
  EXPECT_TRUE(stencilEquals(fb, expected)) << c.label;
  EXPECT_TRUE(samePlane(colorMaskPlane(fb), expected, kW, kH)) << c.label;

  const RasterStats& st = rast.stats();
  const uint64_t culled = uint64_t(!c.ccwDrawn) + uint64_t(!c.cwDrawn);
  const uint64_t fragments = Scene::count(expected);
  EXPECT_EQ(st.trianglesSubmitted, 2u);
  EXPECT_EQ(st.trianglesCulled, culled);
  EXPECT_EQ(st.trianglesClippedAway, 0u);
  EXPECT_EQ(st.trianglesDegenerate, 0u);
  EXPECT_EQ(st.fragmentsCovered, fragments);
  EXPECT_EQ(st.fragmentsPassed, fragments);
  EXPECT_EQ(st.stencilWrites, fragments) << "every fragment changes 0 to 1";
}

INSTANTIATE_TEST_SUITE_P(
    FacesAndWindings, Culling,
    ::testing::Values(
        CullCase{false, CullFace::FrontAndBack, FrontFace::CounterClockwise, true, true, "disabled"},
        CullCase{true, CullFace::Back, FrontFace::CounterClockwise, true, false, "back_ccw"},
        CullCase{true, CullFace::Front, FrontFace::CounterClockwise, false, true, "front_ccw"},
        CullCase{true, CullFace::FrontAndBack, FrontFace::CounterClockwise, false, false, "both_ccw"},
        CullCase{true, CullFace::Back, FrontFace::Clockwise, false, true, "back_cw"},
        CullCase{true, CullFace::Front, FrontFace::Clockwise, true, false, "front_cw"},
        CullCase{true, CullFace::FrontAndBack, FrontFace::Clockwise, false, false, "both_cw"}),
    [](const auto& info) { return std::string(info.param.label); });

// Facing is decided after projection: a triangle whose eye-space winding is
// counter-clockwise but which is seen from behind projects clockwise.
TEST(CullingPerspective, FacingFromWindowCoordinates) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kW);
  clearAll(rast, fb);
  RenderState s;
  s.cull.enabled = true;  // cull back faces, CCW front
  // Clip positions with different w; window winding computed from x/w, y/w.
  std::vector<glm::vec4> tri = {{-0.8f, -0.8f, 0.0f, 1.0f}, {1.2f, -0.6f, 0.0f, 2.0f}, {-0.1f, 2.4f, 0.0f, 3.0f}};
  const bool ccw = windowArea2(tri[0], tri[1], tri[2]) > 0;
  drawTriangles(rast, fb, s, tri);
  EXPECT_EQ(rast.stats().trianglesCulled, ccw ? 0u : 1u);
  std::swap(tri[1], tri[2]);
  rast.resetStats();
  drawTriangles(rast, fb, s, tri);
  EXPECT_EQ(rast.stats().trianglesCulled, ccw ? 1u : 0u);
}

// ---------------------------------------------------------------------------
// Statistics of triangles that produce nothing.
// ---------------------------------------------------------------------------

TEST(RasterStatistics, ZeroAreaTriangleIsDegenerate) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(16, 16);
  clearAll(rast, fb);
  drawTriangles(rast, fb, countingState(),
                {clipFromFixed(fx(1, 0, 1, 0), 16, 16), clipFromFixed(fx(5, 0, 5, 0), 16, 16),
                 clipFromFixed(fx(9, 0, 9, 0), 16, 16)});
  EXPECT_EQ(rast.stats().trianglesSubmitted, 1u);
  EXPECT_EQ(rast.stats().trianglesDegenerate, 1u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 0u);
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(256, 0)));
}

TEST(RasterStatistics, TriangleBeyondFarPlaneIsClippedAway) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(16, 16);
  clearAll(rast, fb);
  drawTriangles(rast, fb, countingState(), fullScreenTriangle(true, 1.5f));
  EXPECT_EQ(rast.stats().trianglesSubmitted, 1u);
  EXPECT_EQ(rast.stats().trianglesClippedAway, 1u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 0u);
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(256, 0)));
}

TEST(RasterStatistics, TriangleBehindTheEyeIsClippedAway) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(16, 16);
  clearAll(rast, fb);
  drawTriangles(rast, fb, countingState(), {{-1, -1, 0.5f, -1}, {1, -1, 0.5f, -2}, {0, 1, 0.5f, -1.5f}});
  EXPECT_EQ(rast.stats().trianglesClippedAway, 1u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 0u);
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(256, 0)));
}

TEST(RasterStatistics, FailedTestsAreCoveredButNotPassed) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(16, 16);
  clearAll(rast, fb);
  RenderState s;
  s.stencil.enabled = true;
  s.stencil.front.func = CompareFunc::Never;
  drawTriangles(rast, fb, s, fullScreenTriangle());
  EXPECT_EQ(rast.stats().trianglesRasterized, 1u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 256u);
  EXPECT_EQ(rast.stats().fragmentsPassed, 0u);
  EXPECT_EQ(rast.stats().stencilWrites, 0u) << "KEEP changes nothing";
}

TEST(RasterStatistics, AccumulateUntilReset) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(16, 16);
  clearAll(rast, fb);
  drawTriangles(rast, fb, RenderState{}, fullScreenTriangle());
  drawTriangles(rast, fb, RenderState{}, fullScreenTriangle());
  EXPECT_EQ(rast.stats().trianglesSubmitted, 2u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 512u);
  rast.resetStats();
  EXPECT_EQ(rast.stats().trianglesSubmitted, 0u);
  EXPECT_EQ(rast.stats().fragmentsCovered, 0u);
}

}  // namespace
}  // namespace sl::raster::test
