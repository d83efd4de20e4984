// Clipping (GL 4.5 §13.5): near/far planes with vertices behind the eye,
// user clip distances, vertices at infinity (shadow-volume extrusion with an
// infinite far plane), the guard band, glClipControl depth modes and the
// viewport.
//
// Expected pixel sets are analytic: for each pixel centre the clip-space
// point of the triangle seen through that centre is solved for
// (solveClipTriangle), and the pixel is covered iff that point has
// non-negative barycentrics and lies in the clip volume and the enabled user
// half-spaces. Each scene first asserts that no pixel centre lies within
// tol::kEdgeMarginPixels of the boundary, so the sets are compared exactly.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "raster/stage2_clip.h"
#include "raster_test_util.h"
#include "tolerances.h"

namespace sl::raster::test {
namespace {

// A set of triangles in clip space with what GL would clip them against.
struct ClipScene {
  int width = 64, height = 64;
  std::vector<glm::vec4> clip;                                   // 3 per triangle
  std::vector<std::array<float, kMaxClipPlanes>> clipDistances;  // per vertex, or empty
  uint8_t clipDistanceEnabled = 0;
  DepthMode depthMode = DepthMode::NegativeOneToOne;

  struct Sample {
    bool covered = false;
    double depth = 0.0;
  };

  // The analytic answer at NDC (xn, yn): the union over the triangles.
  Sample at(double xn, double yn) const {
    for (size_t t = 0; t + 2 < clip.size(); t += 3) {
      const ClipHit hit = solveClipTriangle(toDouble(clip[t], clip[t + 1], clip[t + 2]), xn, yn);
      if (!hit.valid || hit.l.x < 0 || hit.l.y < 0 || hit.l.z < 0) continue;
      const glm::dvec4 p = hit.p;
      if (p.w <= 0) continue;  // the point behind the eye on the centre's line
      const double zMin = depthMode == DepthMode::NegativeOneToOne ? -p.w : 0.0;
      if (p.z < zMin || p.z > p.w) continue;
      bool inside = true;
      for (int i = 0; i < kMaxClipPlanes && !clipDistances.empty(); ++i) {
        if (!(clipDistanceEnabled & (1u << i))) continue;
        const double d = hit.l.x * clipDistances[t][i] + hit.l.y * clipDistances[t + 1][i] +
                         hit.l.z * clipDistances[t + 2][i];
        inside = inside && d >= 0;
      }
      if (!inside) continue;
      return {true, windowDepth(p, depthMode)};
    }
    return {};
  }

  double ndcX(double x) const { return ndcXFromImage(x, width); }
  double ndcY(double y) const { return ndcYFromImage(y, height); }

  // Pixel centres whose classification changes within the edge margin.
  int ambiguousPixels() const {
    const double m = tol::kEdgeMarginPixels;
    int ambiguous = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const bool c = at(ndcX(x + 0.5), ndcY(y + 0.5)).covered;
        for (double dx : {-m, 0.0, m})
          for (double dy : {-m, 0.0, m})
            if (at(ndcX(x + 0.5 + dx), ndcY(y + 0.5 + dy)).covered != c) {
              ++ambiguous;
              goto next;
            }
      next:;
      }
    return ambiguous;
  }

  // |d depth / dx| + |d depth / dy| in pixels at a covered centre (numeric).
  double depthSlopeL1(int x, int y) const {
    const double h = 1e-3;
    const double d0 = at(ndcX(x + 0.5), ndcY(y + 0.5)).depth;
    double slope = 0;
    for (auto [dx, dy] : {std::pair{h, 0.0}, std::pair{-h, 0.0}, std::pair{0.0, h}, std::pair{0.0, -h}}) {
      const Sample s = at(ndcX(x + 0.5 + dx), ndcY(y + 0.5 + dy));
      if (s.covered) slope = std::max(slope, std::fabs(s.depth - d0) / h);
    }
    return 2 * slope;
  }
};

// Draws the scene counting coverage in the stencil and recording depth,
// then compares coverage exactly and depth to the analytic value.
void expectScene(const ClipScene& scene, int minCovered, bool checkDepth = true) {
  ASSERT_EQ(scene.ambiguousPixels(), 0) << "test geometry: a pixel centre lies on a clip boundary";
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(scene.width, scene.height, 0);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 0);
  RenderState s = countingState();
  s.depth = depthRecordingState().depth;
  s.clipDistanceEnabled = scene.clipDistanceEnabled;
  s.depthMode = scene.depthMode;
  Geometry g;
  g.clip = scene.clip;
  g.clipDistances = scene.clipDistances;
  rast.draw(fb, makeDraw(s, std::move(g), {}));
  rast.finish();

  std::vector<uint8_t> expected(size_t(scene.width) * scene.height, 0);
  int covered = 0;
  for (int y = 0; y < scene.height; ++y)
    for (int x = 0; x < scene.width; ++x) {
      const ClipScene::Sample sample = scene.at(scene.ndcX(x + 0.5), scene.ndcY(y + 0.5));
      if (!sample.covered) continue;
      expected[fb.pixelIndex(x, y)] = 1;
      ++covered;
      if (!checkDepth || stencilAt(fb, x, y) != 1) continue;
      const float d = depthAt(fb, x, y);
      EXPECT_LE(d, 1.0f) << "depth beyond the far plane at " << x << "," << y;
      EXPECT_GE(d, 0.0f) << "depth before the near plane at " << x << "," << y;
      EXPECT_NEAR(d, sample.depth, tol::depthSnapped(1.0, scene.depthSlopeL1(x, y))) << "pixel " << x << "," << y;
    }
  EXPECT_GE(covered, minCovered) << "test geometry covers too little to mean something";
  EXPECT_TRUE(stencilEquals(fb, expected));
}

glm::vec4 project(const glm::dmat4& clipFromEye, glm::dvec4 pEye) { return glm::vec4(clipFromEye * pEye); }

glm::dmat4 perspectiveNO() { return glm::perspective(glm::radians(60.0), 1.0, 0.5, 50.0); }

// ---------------------------------------------------------------------------
// Near and far planes.
// ---------------------------------------------------------------------------

ClipScene eyeTriangles(const glm::dmat4& clipFromEye, std::initializer_list<glm::dvec3> eyePoints) {
  ClipScene scene;
  for (const glm::dvec3& p : eyePoints) scene.clip.push_back(project(clipFromEye, glm::dvec4(p, 1.0)));
  return scene;
}

TEST(ClipNear, OneVertexBehindTheEye) {
  // (0.5, 1.5, +2) is behind the eye: clip w = -2.
  const ClipScene scene = eyeTriangles(perspectiveNO(), {{-2.0, -1.0, -4.0}, {3.0, -0.5, -6.0}, {0.5, 1.5, 2.0}});
  ASSERT_LT(scene.clip[2].w, 0.0f);
  expectScene(scene, 300);
}

TEST(ClipNear, TwoVerticesBehindTheEye) {
  const ClipScene scene = eyeTriangles(perspectiveNO(), {{-1.1767, -0.9, -3.0}, {2.5, 0.3, 1.5}, {-0.7, 2.1, 0.8}});
  ASSERT_LT(scene.clip[1].w, 0.0f);
  ASSERT_LT(scene.clip[2].w, 0.0f);
  expectScene(scene, 100);
}

TEST(ClipNear, VertexInTheEyePlane) {
  // w = 0 exactly at the third vertex (eye z = 0): outside the near plane.
  const ClipScene scene = eyeTriangles(perspectiveNO(), {{-1.6726, -1.1, -3.5}, {2.2, -0.4, -5.0}, {0.3, 1.0, 0.0}});
  ASSERT_EQ(scene.clip[2].w, 0.0f);
  expectScene(scene, 100);
}

TEST(ClipNear, CrossingNearAndFar) {
  const ClipScene scene = eyeTriangles(perspectiveNO(), {{-1.767, -2.0, 1.0}, {30.0, -12.0, -80.0}, {-9.0, 25.0, -70.0}});
  expectScene(scene, 300);
}

// A quad of two triangles sharing an edge that crosses the near plane: the
// clipper cuts the shared edge once for each triangle and the two cuts must
// agree, or the union shows a crack or a double count along the edge.
TEST(ClipNear, SharedEdgeAcrossNearPlaneIsWatertight) {
  const glm::dvec3 a(-2.5, -1.5, -6.0), b(2.0, -1.0, -3.0), c(1.5, 2.0, 2.5), d(-2.0, 1.5, -1.0);
  const ClipScene scene = eyeTriangles(perspectiveNO(), {a, b, c, a, c, d});
  expectScene(scene, 500);
}

// ---------------------------------------------------------------------------
// User clip distances (gl_ClipDistance, §13.5.1).
// ---------------------------------------------------------------------------

// A full-screen triangle (w = 1) whose vertex shader writes
// clipDistance[i] = plane_i . (x, y, z, 1) in NDC, so the interpolated
// distance at a pixel centre is the plane at that centre.
ClipScene clipDistanceScene(uint8_t enabled) {
  const glm::dvec4 planes[kMaxClipPlanes] = {
      {1.0, -0.3, 0.0, 0.1},     // 0: x - 0.3 y + 0.1 >= 0
      {0.0, 0.0, 0.0, -1.0},     // 1: never satisfied: clips everything if enabled
      {0.0, 0.0, 0.0, 1.0},      // 2: always satisfied
      {-0.2, -1.0, 0.0, 0.5511}, // 3: y <= 0.5511 - 0.2 x
      {0.7, 0.7, 0.0, 0.9},      // 4
      {0.0, 0.0, 0.0, -1.0},     // 5: never
      {-1.0, 0.05, 0.0, 0.93},   // 6: x <= 0.93 + 0.05 y
      {0.0, 0.0, 0.0, -1.0}};    // 7: never
  ClipScene scene;
  scene.clip = fullScreenTriangle(true, 0.25f);
  scene.clipDistanceEnabled = enabled;
  for (const glm::vec4& v : scene.clip) {
    std::array<float, kMaxClipPlanes> d{};
    for (int i = 0; i < kMaxClipPlanes; ++i) d[i] = float(glm::dot(planes[i], glm::dvec4(v)));
    scene.clipDistances.push_back(d);
  }
  return scene;
}

TEST(ClipDistance, OnePlaneKeepsThePositiveSide) { expectScene(clipDistanceScene(0b0000'0001), 1000); }

// Plane 0's half-plane written to each clip distance in turn, and only that
// one enabled: every index is read, classified and clipped on its own.
TEST(ClipDistance, EveryIndexClipsOnItsOwn) {
  for (int k = 0; k < kMaxClipPlanes; ++k) {
    SCOPED_TRACE("clip distance " + std::to_string(k));
    ClipScene scene = clipDistanceScene(uint8_t(1u << k));
    for (std::array<float, kMaxClipPlanes>& d : scene.clipDistances) {
      const float kept = d[0];
      d.fill(-1.0f);  // the others would clip everything, were they read as enabled
      d[size_t(k)] = kept;
    }
    expectScene(scene, 1000);
  }
}

TEST(ClipDistance, SeveralPlanesIntersect) { expectScene(clipDistanceScene(0b0101'1001), 500); }

TEST(ClipDistance, DisabledBitsAreIgnored) {
  // Planes 1, 5, 7 reject everything, but they are not enabled.
  const ClipScene scene = clipDistanceScene(0b0000'1101);
  expectScene(scene, 500);
}

TEST(ClipDistance, NegativeEverywhereClipsEverything) {
  ClipScene scene = clipDistanceScene(0b0000'0010);
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(scene.width, scene.height, 0);
  clearAll(rast, fb);
  RenderState s = countingState();
  s.clipDistanceEnabled = scene.clipDistanceEnabled;
  Geometry g;
  g.clip = scene.clip;
  g.clipDistances = scene.clipDistances;
  rast.draw(fb, makeDraw(s, std::move(g), {}));
  rast.finish();
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(fb.stencil().size(), 0)));
}

// Perspective: distances written in eye space, d = plane . pEye, are linear
// in clip space, so the clipped boundary is the eye-space plane.
TEST(ClipDistance, EyeSpacePlaneUnderPerspective) {
  const glm::dmat4 clipFromEye = perspectiveNO();
  const glm::dvec3 eye[3] = {{-3.0, -2.0, -4.0}, {4.0685, -1.0, -9.0}, {-1.0, 3.5, -6.0}};
  const glm::dvec4 plane(0.6, -0.8, 0.1, 0.9);  // 0.6 x - 0.8 y + 0.1 z + 0.9 >= 0
  ClipScene scene;
  scene.clipDistanceEnabled = 1u << 2;
  for (const glm::dvec3& p : eye) {
    scene.clip.push_back(project(clipFromEye, glm::dvec4(p, 1.0)));
    std::array<float, kMaxClipPlanes> d{};
    d[2] = float(glm::dot(plane, glm::dvec4(p, 1.0)));
    scene.clipDistances.push_back(d);
  }
  expectScene(scene, 300);
}

// ---------------------------------------------------------------------------
// Vertices at infinity: shadow-volume side quads with glm::infinitePerspective.
// ---------------------------------------------------------------------------

// The side quad of edge (a, b) lit from `light`, extruded to infinity:
// a, b, (b - light, 0), (a - light, 0) as the triangles (a, b, b_inf) and
// (a, b_inf, a_inf). In clip space the points at infinity have z_c == w_c
// exactly (infinitePerspective: z_c = -z - 2n w, w_c = -z, and w = 0), so
// they lie on the far plane and are not clipped; the quad covers the pixels
// whose centre ray meets {light + s (a - light) + t (b - light), s, t >= 0,
// s + t >= 1} in front of the near plane.
ClipScene extrudedQuad(glm::dvec3 light, glm::dvec3 a, glm::dvec3 b) {
  const glm::dmat4 clipFromEye = glm::infinitePerspective(glm::radians(70.0), 1.0, 0.25);
  const glm::vec4 ca = project(clipFromEye, glm::dvec4(a, 1.0));
  const glm::vec4 cb = project(clipFromEye, glm::dvec4(b, 1.0));
  const glm::vec4 aInf = project(clipFromEye, glm::dvec4(a - light, 0.0));
  const glm::vec4 bInf = project(clipFromEye, glm::dvec4(b - light, 0.0));
  ClipScene scene;
  scene.clip = {ca, cb, bInf, ca, bInf, aInf};
  return scene;
}

TEST(ClipInfinity, ExtrudedQuadAwayFromViewer) {
  const ClipScene scene = extrudedQuad({1.0822, 3.0, -2.0}, {-1.5, 0.5, -5.0}, {1.0, 0.2, -4.0});
  // Points at infinity in front of the viewer: on the far plane exactly.
  ASSERT_GT(scene.clip[2].w, 0.0f);
  ASSERT_EQ(scene.clip[2].z, scene.clip[2].w);
  ASSERT_EQ(scene.clip[5].z, scene.clip[5].w);
  expectScene(scene, 300);
}

TEST(ClipInfinity, ExtrudedQuadTowardsAndPastTheViewer) {
  // Light beyond the occluder: the extrusion runs towards the camera and
  // past it, the points at infinity have w_c < 0.
  const ClipScene scene = extrudedQuad({0.6507, 1.0, -10.0}, {-1.0, -0.5, -4.0}, {1.2, -0.3, -5.0});
  ASSERT_LT(scene.clip[2].w, 0.0f);
  ASSERT_LT(scene.clip[5].w, 0.0f);
  expectScene(scene, 300);
}

// A whole side quad lit from the side: one infinite vertex ahead of the
// viewer and one behind (w_c of opposite signs).
TEST(ClipInfinity, ExtrudedQuadMixedSigns) {
  const ClipScene scene = extrudedQuad({-3.8356, 0.5, -3.0}, {-1.0, -0.8, -2.0}, {0.5, 0.9, -4.5});
  ASSERT_NE(scene.clip[2].w > 0.0f, scene.clip[5].w > 0.0f);
  expectScene(scene, 300);
}

// ---------------------------------------------------------------------------
// The guard band: vertices far outside it are clipped in homogeneous space,
// and triangles sharing an edge stay watertight after that clip.
// ---------------------------------------------------------------------------

// Image-space points far beyond the guard band (kGuardBandPixels = 32768)
// on the line through P0 = (32, 32 + 1/16) with direction (4, 3). At pixel
// centres 4 (y - P0.y) - 3 (x - P0.x) = 4j - 3i + integer + 1/4, so every
// centre is at least 0.25 / 5 = 0.05 pixel from the line. All coordinates
// are dyadic with few bits: exact in float as NDC.
glm::vec4 farImagePoint(double alongLine, double acrossLine, float zNdc) {
  const double x = 32.0 + 4.0 * alongLine - 3.0 * acrossLine;
  const double y = 32.0625 + 3.0 * alongLine + 4.0 * acrossLine;
  return clipFromImage(x, y, zNdc, 64, 64);
}

TEST(ClipGuardBand, HugeTriangleEdgeCrossingTheFramebuffer) {
  ClipScene scene;
  // 128000 pixels out along the line, 150000 to one side.
  scene.clip = {farImagePoint(-32000, 0, 0.0f), farImagePoint(32000, 0, 0.0f), farImagePoint(-2000, 30000, 0.0f)};
  ASSERT_GT(std::fabs(scene.clip[0].x) * 32, float(kGuardBandPixels));
  expectScene(scene, 1000);
}

TEST(ClipGuardBand, HugeTrianglesSharingAnEdgeAreWatertight) {
  ClipScene scene;
  const glm::vec4 a = farImagePoint(-32000, 0, 0.0f), b = farImagePoint(32000, 0, 0.5f);
  const glm::vec4 c = farImagePoint(-2000, 30000, -0.25f), d = farImagePoint(5000, -30000, 0.125f);
  scene.clip = {a, b, c, a, d, b};
  expectScene(scene, 64 * 64);
}

// A fan whose centre and rim both lie far beyond the guard band, with 120
// spokes crossing the framebuffer at random heights and a slope of about
// 0.37 (not a lattice direction, so every spoke passes close to some pixel
// centres). Every spoke is an edge shared by two triangles and is clipped
// against the guard band at both ends; at 2^15 pixels a float ulp is one
// sub-pixel step, so the two triangles' clipped spoke vertices must be
// computed identically (e.g. always from the inside vertex towards the
// outside one) or the spoke shifts between them by a few hundredths of a
// pixel and a centre next to it is counted twice or not at all. The union
// covers the whole framebuffer: the expected stencil is 1 everywhere.
TEST(ClipGuardBand, FanOfHugeTrianglesIsWatertight) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> offset(-60.0, 60.0);
  std::vector<double> crossings = {-2000.0, 2000.0};
  for (int k = 0; k < 120; ++k) crossings.push_back(offset(rng));
  std::sort(crossings.begin(), crossings.end());
  const glm::dvec2 centre(32.0 - 150000.0, 32.0 - 55500.0);
  auto rim = [&](double s) {
    // The spoke through (32, 32 + s), extended to 2.2 times that distance.
    const glm::dvec2 r = centre + 2.2 * (glm::dvec2(32.0, 32.0 + s) - centre);
    return clipFromImage(r.x, r.y, 0.3, 64, 64);
  };
  std::vector<glm::vec4> clip;
  for (size_t k = 0; k + 1 < crossings.size(); ++k) {
    clip.push_back(clipFromImage(centre.x, centre.y, -0.2, 64, 64));
    clip.push_back(rim(crossings[k]));
    clip.push_back(rim(crossings[k + 1]));
  }
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(64, 64, 0);
  clearAll(rast, fb);
  drawTriangles(rast, fb, countingState(), clip);
  EXPECT_TRUE(stencilEquals(fb, std::vector<uint8_t>(64 * 64, 1)));
}

TEST(ClipGuardBand, ExtrudedQuadAtInfinityFromCloseRange) {
  // Extrusion directions nearly parallel to the image plane (eye z of the
  // direction -0.003 and -0.005): the points at infinity project tens of
  // thousands of pixels away, beyond the guard band.
  const ClipScene scene = extrudedQuad({-5.0, 0.0, -0.3}, {-0.2, -0.05, -0.303}, {0.25, 0.1, -0.305});
  for (int k : {2, 5})
    ASSERT_GT(std::fabs(scene.clip[k].x / scene.clip[k].w) * 32, float(kGuardBandPixels)) << "vertex " << k;
  expectScene(scene, 300);
}

// ---------------------------------------------------------------------------
// glClipControl depth mode (GL 4.5 §13.5, §13.6.1).
// ---------------------------------------------------------------------------

// Orthographic: z_c = (x - 32) / 32 across a 64-pixel-wide framebuffer.
// NegativeOneToOne keeps all of it with depth z/2 + 1/2; ZeroToOne clips
// z < 0 (columns 0..31) and maps depth = z_c / w_c.
ClipScene depthModeScene(DepthMode mode) {
  ClipScene scene;
  scene.height = 16;
  scene.depthMode = mode;
  auto v = [&](double x, double y) { return clipFromImage(x, y, (x - 32.0) / 32.0, scene.width, scene.height); };
  scene.clip = {v(0, 0), v(0, 16), v(64, 16), v(0, 0), v(64, 16), v(64, 0)};
  return scene;
}

TEST(ClipDepthMode, NegativeOneToOneKeepsAll) { expectScene(depthModeScene(DepthMode::NegativeOneToOne), 64 * 16); }

TEST(ClipDepthMode, ZeroToOneClipsNegativeZ) {
  const ClipScene scene = depthModeScene(DepthMode::ZeroToOne);
  expectScene(scene, 32 * 16);
  // Column 32 is the first kept: its centre has z = 0.5 / 32.
  EXPECT_TRUE(scene.at(scene.ndcX(32.5), 0.0).covered);
  EXPECT_FALSE(scene.at(scene.ndcX(31.5), 0.0).covered);
}

// Perspective with the zero-to-one matrix: the near plane maps to depth 0.
TEST(ClipDepthMode, ZeroToOnePerspectiveNearMapsToZero) {
  const glm::dmat4 clipFromEye = glm::perspectiveRH_ZO(glm::radians(60.0), 1.0, 0.5, 50.0);
  ClipScene scene = eyeTriangles(clipFromEye, {{-2.0, -1.0, -4.0}, {3.0, -0.5, -6.0}, {0.5, 1.5, 2.0}});
  scene.depthMode = DepthMode::ZeroToOne;
  expectScene(scene, 300);
  // The analytic depth at eye z = -near is 0 for this matrix.
  const glm::dvec4 onNear = clipFromEye * glm::dvec4(0.1, 0.2, -0.5, 1.0);
  EXPECT_NEAR(onNear.z / onNear.w, 0.0, 1e-12);
}

// ---------------------------------------------------------------------------
// Viewport (GL 4.5 §13.6.1): NDC [-1, 1] maps to the viewport rectangle,
// given in window coordinates with y up from the bottom.
// ---------------------------------------------------------------------------

TEST(ClipViewport, FullScreenTriangleFillsExactlyTheViewport) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(32, 32, 0);
  clearAll(rast, fb);
  RenderState s = countingState();
  s.viewport = {8, 4, 16, 8};
  drawTriangles(rast, fb, s, fullScreenTriangle());
  // Columns 8..23; window rows 4..11 from the bottom are image rows 20..27.
  std::vector<uint8_t> expected(32 * 32, 0);
  for (int y = 20; y <= 27; ++y)
    for (int x = 8; x <= 23; ++x) expected[fb.pixelIndex(x, y)] = 1;
  EXPECT_TRUE(stencilEquals(fb, expected));
}

TEST(ClipViewport, TriangleMapsThroughViewport) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(32, 32, 0);
  clearAll(rast, fb);
  RenderState s = countingState();
  s.viewport = {4, 2, 16, 16};  // window x in [4, 20), y in [2, 18): image y in (14, 30]
  // NDC (-1,-1) -> window (4, 2) -> image (4, 30); (1,-1) -> image (20, 30); (-1,1) -> image (4, 14).
  drawTriangles(rast, fb, s, {{-1, -1, 0, 1}, {1, -1, 0, 1}, {-1, 1, 0, 1}});
  const std::array<FixedPoint, 3> image = {fx(4, 0, 30, 0), fx(20, 0, 30, 0), fx(4, 0, 14, 0)};
  std::vector<uint8_t> expected(32 * 32, 0);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) expected[fb.pixelIndex(x, y)] = coversTopLeft(image, x, y) ? 1 : 0;
  EXPECT_TRUE(stencilEquals(fb, expected));
}


// ---------------------------------------------------------------------------
// Vertices made on the w > 0 plane (depth clamp on, so no near plane).
// ---------------------------------------------------------------------------

// The clipper's new vertex has w near 1e-30 while the float rounding of its
// interpolated x is about 1e-6: x / w once reached 1e20, past the
// fixed-point budget, and the edge functions overflowed (found by
// fuzz_raster; the sanitizer build reports the overflow). Such a vertex now
// sits on the guard band: each pixel is still counted at most once.
TEST(ClipGuardBand, VertexOnTheWPlaneStaysInTheBand) {
  const std::vector<std::vector<glm::vec4>> triangles = {
      {{1e-3f, 0.7f, 0.5f, 1.0f}, {0.9f, -0.3f, 0.5f, 1.0f}, {-123.456f, 77.7f, 0.5f, -0.987654f}},
      {{-0.8f, -0.6f, 0.25f, 1.0f}, {-0.1f, 0.9f, 0.25f, 1.0f}, {3.14159f, -271.828f, 0.25f, -1.61803f}},
  };
  for (const std::vector<glm::vec4>& triangle : triangles) {
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(64, 64, 0);
    clearAll(rast, fb, glm::vec4(0.0f), 1.0f, 0);
    RenderState state = countingState();
    state.depth.clamp = true;
    Geometry g;
    g.clip = triangle;
    rast.draw(fb, makeDraw(state, std::move(g), {}));
    rast.finish();
    int covered = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        ASSERT_LE(stencilAt(fb, x, y), 1) << x << "," << y;
        covered += stencilAt(fb, x, y);
      }
    EXPECT_GT(covered, 64 * 64 / 8);  // the visible part reaches far across the target
  }
}

// The same at the stage itself: a vertex on the w plane whose x is float
// rounding lands on the guard band, not 1e24 pixels away.
TEST(ClipGuardBand, WindowTransformKeepsRoundedVerticesOnTheBand) {
  const ClipContext ctx = makeClipContext(RenderState{}, 0, 64, 64);
  VertexOut v;
  v.clip = glm::vec4(3.8e-6f, -2.1e-6f, 0.0f, 1.0e-30f);
  WindowVertex w;
  ASSERT_TRUE(toWindow(ctx, v, w));
  const double band = double(kGuardBandPixels) + 64.0;
  EXPECT_LE(std::abs(w.x), band);
  EXPECT_LE(std::abs(w.y), band);
  EXPECT_GT(w.x, 64.0);  // still on its own side: to the right...
  EXPECT_GT(w.y, 64.0);  // ...and below (y down)
}

// ---------------------------------------------------------------------------
// Stage 1's block of vertices against the scalar stages, vertex by vertex.
// ---------------------------------------------------------------------------

// Halves of a subpixel, their neighbours and values near the fixed-point
// budget's edge: snapToSubpixels rounds as std::llround does.
TEST(Snapping, RoundsAsLlroundDoes) {
  std::vector<double> pixels;
  for (int k = -6000; k <= 6000; ++k) pixels.push_back(k / (2.0 * kSubpixelScale));
  for (const double big : {65535.5, 65535.998046875, -65536.001953125, 12345.678}) pixels.push_back(big);
  const size_t exact = pixels.size();
  for (size_t i = 0; i < exact; ++i) {
    pixels.push_back(std::nextafter(pixels[i], 1e9));
    pixels.push_back(std::nextafter(pixels[i], -1e9));
  }
  for (const double p : pixels)
    ASSERT_EQ(snapToSubpixels(p), double(std::llround(p * kSubpixelScale))) << std::hexfloat << p;
}

// A clip coordinate: mostly ordinary, sometimes one of the values that test
// each plane's comparison and the division (zeros, w on the w plane,
// infinities, NaN, values past the guard band).
float clipCoordinate(std::mt19937& rng, float scale) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  static constexpr float kSpecial[] = {0.0f, -0.0f, 1e-30f, -1e-30f, 1e-31f, 1.0f, -1.0f, kInf, -kInf,
                                       std::numeric_limits<float>::quiet_NaN(), 1e30f, -1e30f, 3.8e-6f};
  std::uniform_int_distribution<int> pick(0, 15);
  const int p = pick(rng);
  if (p < int(std::size(kSpecial)) && pick(rng) < 3) return kSpecial[p];
  return std::uniform_real_distribution<float>(-scale, scale)(rng);
}

TEST(WindowBlock, GivesEachVertexWhatTheScalarStagesGive) {
  std::mt19937 rng(20261225);
  int finiteSeen = 0, clippedSeen = 0;
  for (const DepthMode mode : {DepthMode::NegativeOneToOne, DepthMode::ZeroToOne})
    for (const bool clamp : {false, true})
      for (const uint8_t userPlanes : {uint8_t(0), uint8_t(0b1010'0101)})
        for (const Viewport viewport : {Viewport{}, Viewport{7, -3, 300, 20}})
          for (const DepthRange range : {DepthRange{0.0f, 1.0f}, DepthRange{0.75f, 0.25f}}) {
            RenderState state;
            state.depthMode = mode;
            state.depth.clamp = clamp;
            state.clipDistanceEnabled = userPlanes;
            state.viewport = viewport;
            state.depthRange = range;
            const ClipContext ctx = makeClipContext(state, 0, 64, 48);
            // Blocks full and partial: the loops' vector bodies and their tails.
            for (const int count : {kWindowBlockSize, 37, 1}) {
              std::vector<VertexOut> vertices(static_cast<size_t>(count));
              for (VertexOut& v : vertices) {
                const float w = clipCoordinate(rng, 4.0f);
                v.clip = glm::vec4(clipCoordinate(rng, 1.5f * w), clipCoordinate(rng, 1.5f * w),
                                   clipCoordinate(rng, 1.5f * w), w);
                for (float& d : v.clipDistance) d = clipCoordinate(rng, 1.0f);
              }
              WindowBlock block;
              toWindowBlock(ctx, vertices.data(), count, block);
              for (int k = 0; k < count; ++k) {
                const VertexOut& v = vertices[size_t(k)];
                const uint32_t code = vertexOutcode(ctx, v);
                ASSERT_EQ(block.outcode[size_t(k)], code) << k;
                WindowVertex window;
                const bool finite = code == 0 && toWindow(ctx, v, window);
                ASSERT_EQ(bool(block.finite[size_t(k)]), finite) << k;
                clippedSeen += code != 0;
                if (!finite) continue;
                ++finiteSeen;
                EXPECT_EQ(block.subpixelX[size_t(k)], double(std::llround(window.x * kSubpixelScale))) << k;
                EXPECT_EQ(block.subpixelY[size_t(k)], double(std::llround(window.y * kSubpixelScale))) << k;
                EXPECT_EQ(std::bit_cast<uint32_t>(block.depth[size_t(k)]), std::bit_cast<uint32_t>(window.depth));
                EXPECT_EQ(std::bit_cast<uint32_t>(block.invW[size_t(k)]), std::bit_cast<uint32_t>(window.invW));
              }
            }
          }
  // Both outcomes were exercised, about 500 and 2,700 times.
  EXPECT_GT(finiteSeen, 300);
  EXPECT_GT(clippedSeen, 300);
}

}  // namespace
}  // namespace sl::raster::test
