// Depth test, depth writes, window depth values and depth clamp
// (GL 4.5 §13.6 viewport transform, §13.7 depth clamp, §14.6.1 depth
// interpolation, §17.3.6 depth buffer test).
#include <gtest/gtest.h>

#include "raster_test_util.h"
#include "tolerances.h"

namespace sl::raster::test {
namespace {

// ---------------------------------------------------------------------------
// Every function against a cleared depth.
// ---------------------------------------------------------------------------

class DepthCompare : public ::testing::TestWithParam<CompareFunc> {};

// Constant-depth triangles at window depth 0.25, 0.5, 0.75 against a clear
// of 0.5. z_ndc = -0.5, 0, 0.5 map exactly (z * 0.5 + 0.5) and a plane with
// equal vertex depths has zero gradient, so the fragment depth is exactly the
// vertex depth: the tie at 0.5 is an exact tie.
TEST_P(DepthCompare, AgainstClearedDepth) {
  const CompareFunc func = GetParam();
  for (float zNdc : {-0.5f, 0.0f, 0.5f}) {
    const float depth = zNdc * 0.5f + 0.5f;
    SCOPED_TRACE(testing::Message() << name(func) << " fragment depth " << depth << " vs stored 0.5");
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(8, 8);
    clearAll(rast, fb, glm::vec4(0.0f), 0.5f);
    RenderState s;
    s.depth.testEnabled = true;
    s.depth.func = func;
    drawTriangles(rast, fb, s, fullScreenTriangle(true, zNdc));
    const bool pass = comparePasses(func, depth, 0.5f);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        ASSERT_EQ(colorAt(fb, x, y).r, pass ? 1.0f : 0.0f) << x << "," << y;
        ASSERT_EQ(depthAt(fb, x, y), pass ? depth : 0.5f) << x << "," << y;
      }
  }
}

// ---------------------------------------------------------------------------
// Every function against a previously drawn (tilted) triangle.
// ---------------------------------------------------------------------------

// A full-screen triangle with NDC depths zA at its three vertices.
std::vector<glm::vec4> tiltedFullScreen(glm::vec3 zNdc) {
  std::vector<glm::vec4> v = fullScreenTriangle(true);
  for (int k = 0; k < 3; ++k) v[k].z = zNdc[k];
  return v;
}

// The analytic window depth of that triangle at pixel (x, y) of a W x H
// framebuffer: NDC (-1,-1), (3,-1), (-1,3) are image (0,H), (2W,H), (0,-H).
double tiltedDepthAt(glm::vec3 zNdc, int width, int height, int x, int y) {
  const Plane plane = Plane::through({0.0, height, zNdc[0] * 0.5 + 0.5}, {2.0 * width, height, zNdc[1] * 0.5 + 0.5},
                                     {0.0, -height, zNdc[2] * 0.5 + 0.5});
  return plane.at(x + 0.5, y + 0.5);
}

enum class Relation { Same, Nearer, Farther };

TEST_P(DepthCompare, AgainstPreviousTriangle) {
  const CompareFunc func = GetParam();
  constexpr int kW = 16, kH = 16;
  const glm::vec3 zA(-0.5f, 0.25f, 0.125f);
  for (Relation rel : {Relation::Same, Relation::Nearer, Relation::Farther}) {
    SCOPED_TRACE(testing::Message() << name(func) << " relation " << int(rel));
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(kW, kH);
    clearAll(rast, fb);
    drawTriangles(rast, fb, depthRecordingState(), tiltedFullScreen(zA), glm::vec4(0.5f));
    const std::vector<float> depthA = fb.depth();

    // Same vertices: GL's invariance rule (Appendix A) gives the very same
    // fragment depths. Nearer/farther: 1/8 in NDC, far beyond rounding.
    const float dz = rel == Relation::Same ? 0.0f : rel == Relation::Nearer ? -0.125f : 0.125f;
    RenderState s;
    s.depth.testEnabled = true;
    s.depth.func = func;
    drawTriangles(rast, fb, s, tiltedFullScreen(zA + glm::vec3(dz)), glm::vec4(1.0f));

    const bool pass = rel == Relation::Same ? comparePasses(func, 0, 0)
                      : rel == Relation::Nearer ? comparePasses(func, 0, 1)
                                                : comparePasses(func, 1, 0);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const size_t k = fb.pixelIndex(x, y);
        ASSERT_EQ(colorAt(fb, x, y).r, pass ? 1.0f : 0.5f) << x << "," << y;
        if (!pass || rel == Relation::Same) {
          ASSERT_EQ(fb.depth()[k], depthA[k]) << x << "," << y;
        } else {
          const double expected = tiltedDepthAt(zA + glm::vec3(dz), kW, kH, x, y);
          ASSERT_NEAR(fb.depth()[k], expected, tol::depth(1.0)) << x << "," << y;
        }
      }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFuncs, DepthCompare, ::testing::ValuesIn(kAllCompareFuncs),
                         [](const auto& info) { return std::string(name(info.param)); });

// ---------------------------------------------------------------------------
// Depth write mask and disabled test.
// ---------------------------------------------------------------------------

TEST(DepthWrite, MaskOffKeepsDepthButWritesColor) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8);
  clearAll(rast, fb, glm::vec4(0.0f), 0.75f);
  RenderState s;
  s.depth.testEnabled = true;
  s.depth.func = CompareFunc::Less;
  s.depth.writeMask = false;
  drawTriangles(rast, fb, s, fullScreenTriangle(true, -0.5f));  // depth 0.25 passes
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      ASSERT_EQ(depthAt(fb, x, y), 0.75f);
      ASSERT_EQ(colorAt(fb, x, y).r, 1.0f);
    }
}

// GL 4.5 §17.3.6: "If depth buffer testing is disabled ... the depth buffer
// is not updated", whatever the depth mask. Fragments pass regardless of depth.
TEST(DepthWrite, DisabledTestWritesNoDepth) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8);
  clearAll(rast, fb, glm::vec4(0.0f), 0.3f);
  RenderState s;
  s.depth.testEnabled = false;
  s.depth.func = CompareFunc::Never;
  s.depth.writeMask = true;
  drawTriangles(rast, fb, s, fullScreenTriangle(true, 0.5f));  // depth 0.75: behind the stored 0.3
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      ASSERT_EQ(depthAt(fb, x, y), 0.3f);
      ASSERT_EQ(colorAt(fb, x, y).r, 1.0f);
    }
}

// A framebuffer without a depth plane: the depth test always passes
// (GL 4.5 §17.3.6 "If there is no depth buffer, it is as if the depth test
// always passes").
TEST(DepthWrite, NoDepthPlaneMeansTestPasses) {
  Rasterizer rast;
  FramebufferDesc desc;
  desc.width = desc.height = 8;
  desc.depth = false;
  Framebuffer fb(desc);
  clearAll(rast, fb);
  RenderState s;
  s.depth.testEnabled = true;
  s.depth.func = CompareFunc::Never;
  drawTriangles(rast, fb, s, fullScreenTriangle());
  EXPECT_TRUE(samePlane(colorMaskPlane(fb), std::vector<uint8_t>(64, 1), 8, 8));
}

// ---------------------------------------------------------------------------
// Depth values at pixel centres: the plane through the window-space vertices.
// ---------------------------------------------------------------------------

struct DepthPlaneCase {
  const char* label;
  std::array<FixedPoint, 3> image;  // grid-aligned image positions
  glm::vec3 zNdc;
  glm::vec3 w;  // clip w per vertex (perspective when not all 1)
};

class DepthPlane : public ::testing::TestWithParam<DepthPlaneCase> {};

TEST_P(DepthPlane, MatchesAnalyticWindowDepth) {
  const DepthPlaneCase& c = GetParam();
  constexpr int kW = 64, kH = 64;
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  std::vector<glm::vec4> clip;
  glm::dvec3 windowPoints[3];
  double maxZ = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double x = double(c.image[k].x) / kFx, y = double(c.image[k].y) / kFx;
    clip.push_back(clipFromImage(x, y, c.zNdc[k], kW, kH, c.w[k]));
    const double zw = windowDepth(glm::dvec4(clip.back()));
    windowPoints[k] = {x, y, zw};
    maxZ = std::max(maxZ, std::fabs(zw));
  }
  RenderState s = countingState();
  s.depth = depthRecordingState().depth;
  Geometry g;
  g.clip = clip;
  rast.draw(fb, makeDraw(s, std::move(g), [](const FragmentIn& in, FragmentOut& out) {
              out.color[0] = glm::vec4(in.depth, 0.0f, 0.0f, 1.0f);
              return true;
            }));
  rast.finish();

  const Plane plane = Plane::through(windowPoints[0], windowPoints[1], windowPoints[2]);
  std::vector<uint8_t> expectedCoverage(kW * kH, 0);
  int checked = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (!coversTopLeft(c.image, x, y)) continue;
      expectedCoverage[fb.pixelIndex(x, y)] = 1;
      const double expected = plane.at(x + 0.5, y + 0.5);
      EXPECT_NEAR(depthAt(fb, x, y), expected, tol::depth(maxZ)) << c.label << " pixel " << x << "," << y;
      EXPECT_NEAR(colorAt(fb, x, y).r, expected, tol::depth(maxZ)) << "FragmentIn::depth at " << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 200);
  EXPECT_TRUE(stencilEquals(fb, expectedCoverage)) << c.label;
}

INSTANTIATE_TEST_SUITE_P(
    Planes, DepthPlane,
    ::testing::Values(
        DepthPlaneCase{"orthographic", {fx(2, 0, 3, 0), fx(61, 128, 9, 64), fx(20, 17, 62, 200)},
                       {-0.9f, 0.3f, 0.8f}, {1.0f, 1.0f, 1.0f}},
        DepthPlaneCase{"orthographic_near_zero", {fx(1, 0, 1, 0), fx(60, 0, 4, 0), fx(5, 0, 60, 0)},
                       {-0.999f, -0.99f, -0.98f}, {1.0f, 1.0f, 1.0f}},
        // Perspective: w differs per vertex, but window depth is still affine
        // in window coordinates (z_ndc = z_c / w_c is a projective map of a
        // plane, affine on the screen).
        DepthPlaneCase{"perspective", {fx(3, 100, 2, 0), fx(62, 0, 30, 128), fx(10, 64, 61, 32)},
                       {0.2f, 0.9f, 0.6f}, {1.0f, 7.5f, 3.0f}},
        DepthPlaneCase{"perspective_cw", {fx(3, 100, 2, 0), fx(10, 64, 61, 32), fx(62, 0, 30, 128)},
                       {0.95f, -0.4f, 0.1f}, {9.0f, 0.75f, 2.0f}}),
    [](const auto& info) { return std::string(info.param.label); });

// ---------------------------------------------------------------------------
// glDepthRange maps NDC depth into [n, f] (GL 4.5 §13.6.1).
// ---------------------------------------------------------------------------

TEST(DepthRangeMap, LinearBetweenNearAndFar) {
  struct Case { float n, f, zNdc, expected; };
  for (const Case c : {Case{0.25f, 0.75f, -0.5f, 0.375f}, Case{0.25f, 0.75f, 0.5f, 0.625f},
                       Case{1.0f, 0.0f, -0.5f, 0.75f}, Case{0.5f, 0.5f, 0.25f, 0.5f}}) {
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(4, 4);
    clearAll(rast, fb);
    RenderState s = depthRecordingState();
    s.depthRange = {c.n, c.f};
    drawTriangles(rast, fb, s, fullScreenTriangle(true, c.zNdc));
    EXPECT_NEAR(depthAt(fb, 1, 2), c.expected, tol::depth(1.0))
        << "range " << c.n << ".." << c.f << " z_ndc " << c.zNdc;
  }
}

// ---------------------------------------------------------------------------
// Depth clamp (GL 4.5 §13.7): no near/far clipping, depth clamped to range.
// ---------------------------------------------------------------------------

// Two orthographic triangles covering the whole 64x16 framebuffer with
// z_ndc = (x - 32) / 8 in image x: z_ndc = -1 at x = 24 and +1 at x = 40,
// both pixel boundaries, so no pixel centre is near a clip line.
constexpr int kClampW = 64, kClampH = 16;
double clampSceneZNdc(double x) { return (x - 32.0) / 8.0; }

std::vector<glm::vec4> clampScene() {
  auto v = [](double x, double y) { return clipFromImage(x, y, clampSceneZNdc(x), kClampW, kClampH); };
  return {v(0, 0), v(0, 16), v(64, 16), v(0, 0), v(64, 16), v(64, 0)};
}

TEST(DepthClamp, OffClipsAtNearAndFar) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kClampW, kClampH);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  RenderState s = countingState();
  s.depth = depthRecordingState().depth;
  s.depth.clamp = false;
  drawTriangles(rast, fb, s, clampScene());
  std::vector<uint8_t> expected(kClampW * kClampH, 0);
  for (int y = 0; y < kClampH; ++y)
    for (int x = 0; x < kClampW; ++x) {
      const double z = clampSceneZNdc(x + 0.5);
      if (z >= -1.0 && z <= 1.0) {
        expected[fb.pixelIndex(x, y)] = 1;
        EXPECT_NEAR(depthAt(fb, x, y), z * 0.5 + 0.5, tol::depthSnapped(1.0, 1.0 / 16)) << x << "," << y;
      } else {
        EXPECT_EQ(depthAt(fb, x, y), 1.0f) << "clipped pixel written at " << x << "," << y;
      }
    }
  EXPECT_TRUE(stencilEquals(fb, expected)) << "columns 24..39 exactly";
}

TEST(DepthClamp, OnKeepsEverythingAndClampsDepth) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kClampW, kClampH);
  clearAll(rast, fb, glm::vec4(0.0f), 0.5f);
  RenderState s = countingState();
  s.depth = depthRecordingState().depth;
  s.depth.clamp = true;
  Geometry g;
  g.clip = clampScene();
  rast.draw(fb, makeDraw(s, std::move(g), [](const FragmentIn& in, FragmentOut& out) {
              out.color[0] = glm::vec4(in.depth, 0.0f, 0.0f, 1.0f);
              return true;
            }));
  rast.finish();
  for (int y = 0; y < kClampH; ++y)
    for (int x = 0; x < kClampW; ++x) {
      const double expected = std::clamp(clampSceneZNdc(x + 0.5) * 0.5 + 0.5, 0.0, 1.0);
      ASSERT_NEAR(depthAt(fb, x, y), expected, tol::depth(2.5)) << x << "," << y;
      ASSERT_NEAR(colorAt(fb, x, y).r, expected, tol::depth(2.5)) << "FragmentIn::depth at " << x << "," << y;
    }
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(kClampW * kClampH, 1))) << "nothing clipped";
}

// A rasterizer reuses its per-draw work from one finish() to the next: a
// draw without depth clamp must not keep an earlier draw's clamp range.
TEST(DepthClamp, NotKeptByTheNextBatch) {
  constexpr int kW = 16, kH = 16;
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  auto fullScreen = [&](double zNdc) {
    return std::vector<glm::vec4>{clipFromImage(-1, -1, zNdc, kW, kH), clipFromImage(3 * kW, -1, zNdc, kW, kH),
                                  clipFromImage(-1, 3 * kH, zNdc, kW, kH)};
  };
  RenderState clamped = depthRecordingState();
  clamped.depth.clamp = true;
  clamped.depthRange = {0.25f, 0.75f};
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  drawTriangles(rast, fb, clamped, fullScreen(0.0));
  ASSERT_EQ(depthAt(fb, kW / 2, kH / 2), 0.5f);

  // Depth 0.9 lies outside the first draw's range [0.25, 0.75].
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  drawTriangles(rast, fb, depthRecordingState(), fullScreen(0.8));
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) ASSERT_NEAR(depthAt(fb, x, y), 0.9, tol::depth(1.0)) << x << "," << y;
}

// Depth clamp on a perspective triangle that crosses the near plane with all
// w > 0: the part in front of the near plane (z_ndc < -1) is kept, at depth 0.
TEST(DepthClamp, PerspectiveNearCrossingClampsToZero) {
  constexpr int kW = 32, kH = 32;
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  // Vertices on the pixel grid with w in 0.5 .. 4 and z_ndc from -3 to 0.5.
  const std::array<FixedPoint, 3> image = {fx(2, 0, 2, 0), fx(30, 0, 6, 0), fx(8, 0, 29, 0)};
  const glm::vec3 zNdc(-3.0f, 0.5f, 0.25f), w(0.5f, 4.0f, 2.0f);
  std::vector<glm::vec4> clip;
  for (int k = 0; k < 3; ++k)
    clip.push_back(clipFromImage(double(image[k].x) / kFx, double(image[k].y) / kFx, zNdc[k], kW, kH, w[k]));
  RenderState s = countingState();
  s.depth = depthRecordingState().depth;
  s.depth.clamp = true;
  drawTriangles(rast, fb, s, clip);
  const Plane plane = Plane::through({2, 2, zNdc[0] * 0.5 + 0.5}, {30, 6, zNdc[1] * 0.5 + 0.5}, {8, 29, zNdc[2] * 0.5 + 0.5});
  std::vector<uint8_t> expected(kW * kH, 0);
  int clampedPixels = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (!coversTopLeft(image, x, y)) continue;
      expected[fb.pixelIndex(x, y)] = 1;
      const double z = plane.at(x + 0.5, y + 0.5);
      clampedPixels += z < 0.0;
      EXPECT_NEAR(depthAt(fb, x, y), std::clamp(z, 0.0, 1.0), tol::depth(1.0)) << x << "," << y;
    }
  EXPECT_GT(clampedPixels, 20);
  EXPECT_TRUE(stencilEquals(fb, expected)) << "the whole projected triangle";
}

}  // namespace
}  // namespace sl::raster::test
