// Polygon offset (GL 4.5 §14.6.5): o = factor * m + units * r, added to the
// window depth of every fragment of a filled polygon when
// GL_POLYGON_OFFSET_FILL is enabled.
//   m: the maximum depth slope, which an implementation may compute anywhere
//      between max(|dz/dx|, |dz/dy|) and sqrt((dz/dx)^2 + (dz/dy)^2)
//      (window x, y in pixels);
//   r: for a float32 depth buffer, 2^(e - 23) with e the exponent of the
//      largest depth of the primitive: the ulp of that depth, e.g. 2^-24 for
//      depths in [0.5, 1), 2^-25 in [0.25, 0.5).
#include <limits>

#include <gtest/gtest.h>

#include "raster_test_util.h"
#include "tolerances.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 64, kH = 64;

// r for a float depth buffer: the ulp of maxDepth, 2^(floor(log2 maxDepth) - 23).
double minimumResolvableDifference(double maxDepth) { return std::ldexp(1.0, std::ilogb(maxDepth) - 23); }

// A triangle on the pixel grid whose window depth is the plane
// z = z0 + sx * x + sy * y (image coordinates), rounded to float per vertex.
struct OffsetScene {
  std::array<FixedPoint, 3> image = {fx(4, 0, 4, 0), fx(60, 0, 8, 0), fx(10, 0, 60, 0)};
  std::vector<glm::vec4> clip;
  Plane plane;       // through the float vertex depths actually submitted
  double maxDepth = 0;
  OffsetScene(double z0, double sx, double sy) {
    glm::dvec3 pts[3];
    for (int k = 0; k < 3; ++k) {
      const double x = double(image[k].x) / kFx, y = double(image[k].y) / kFx;
      // Window depth rounded to float first: then z_ndc = 2 z - 1 and the
      // rasterizer's z_ndc * 0.5 + 0.5 are both exact.
      const double zWindow = double(float(z0 + sx * x + sy * y));
      clip.push_back(clipFromImage(x, y, 2.0 * zWindow - 1.0, kW, kH));
      pts[k] = {x, y, windowDepth(glm::dvec4(clip.back()))};
      maxDepth = std::max(maxDepth, pts[k].z);
    }
    plane = Plane::through(pts[0], pts[1], pts[2]);
  }
  double mMin() const { return std::max(std::fabs(plane.a), std::fabs(plane.b)); }
  double mMax() const { return std::hypot(plane.a, plane.b); }
};

// Draws the scene with the offset and returns, for every covered pixel, the
// measured offset (depth buffer minus the analytic plane) via the callback.
template <typename Check>
void drawAndMeasure(const OffsetScene& scene, PolygonOffset offset, Check check) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
  RenderState s = depthRecordingState();
  s.polygonOffset = offset;
  drawTriangles(rast, fb, s, scene.clip);
  int covered = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if (!coversTopLeft(scene.image, x, y)) continue;
      ++covered;
      check(x, y, double(depthAt(fb, x, y)) - scene.plane.at(x + 0.5, y + 0.5));
    }
  ASSERT_GT(covered, 1000);
}

// ---------------------------------------------------------------------------
// Units term.
// ---------------------------------------------------------------------------

struct UnitsCase { double depth; float units; };
class OffsetUnits : public ::testing::TestWithParam<UnitsCase> {};

// A flat triangle (m = 0): the offset is exactly units * r.
TEST_P(OffsetUnits, FlatTriangleMovesByUnitsTimesR) {
  const UnitsCase c = GetParam();
  const OffsetScene scene(c.depth, 0.0, 0.0);
  const double r = minimumResolvableDifference(scene.maxDepth);
  const double expected = c.units * r;
  drawAndMeasure(scene, {true, 0.0f, c.units}, [&](int x, int y, double measured) {
    ASSERT_NEAR(measured, expected, tol::depth(scene.maxDepth))
        << "pixel " << x << "," << y << " depth " << c.depth << " r " << r;
  });
}

INSTANTIATE_TEST_SUITE_P(Binades, OffsetUnits,
                         ::testing::Values(UnitsCase{0.6, 1000.0f}, UnitsCase{0.6, -1000.0f},
                                           UnitsCase{0.3, 1000.0f}, UnitsCase{0.3, -1000.0f},
                                           UnitsCase{0.13, 4000.0f}, UnitsCase{0.9, -250.0f}));

// One unit is one ulp of the depth: for a flat triangle at depth d in
// [0.5, 1), units = -1 gives exactly the next float below d, which a second
// pass with LESS then accepts everywhere; units = +1 gives the next float
// above, which LESS rejects everywhere.
TEST(OffsetUnitsExact, OneUnitIsOneUlp) {
  const OffsetScene scene(0.6, 0.0, 0.0);
  const float d = float(scene.plane.c);
  ASSERT_EQ(double(d), scene.plane.c) << "flat scene depth is a float";
  for (float units : {-1.0f, 1.0f}) {
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(kW, kH);
    clearAll(rast, fb, glm::vec4(0.0f), 1.0f);
    drawTriangles(rast, fb, depthRecordingState(), scene.clip, glm::vec4(0.5f));
    RenderState s;
    s.depth.testEnabled = true;
    s.depth.func = CompareFunc::Less;
    s.polygonOffset = {true, 0.0f, units};
    drawTriangles(rast, fb, s, scene.clip, glm::vec4(1.0f));
    const float expectedDepth = units < 0 ? std::nextafter(d, 0.0f) : d;
    const float expectedColor = units < 0 ? 1.0f : 0.5f;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (!coversTopLeft(scene.image, x, y)) continue;
        ASSERT_EQ(depthAt(fb, x, y), expectedDepth) << "units " << units << " at " << x << "," << y;
        ASSERT_EQ(colorAt(fb, x, y).r, expectedColor) << "units " << units << " at " << x << "," << y;
      }
  }
}

// ---------------------------------------------------------------------------
// Slope term: within GL's bounds for m.
// ---------------------------------------------------------------------------

struct SlopeCase { double z0, sx, sy; float factor, units; };
class OffsetSlope : public ::testing::TestWithParam<SlopeCase> {};

TEST_P(OffsetSlope, WithinAllowedBoundsForM) {
  const SlopeCase c = GetParam();
  const OffsetScene scene(c.z0, c.sx, c.sy);
  ASSERT_LT(scene.mMin() * (1 + 1e-3), scene.mMax()) << "the two bounds must differ for the test to mean something";
  const double r = minimumResolvableDifference(scene.maxDepth);
  const double a = c.factor * scene.mMin(), b = c.factor * scene.mMax();
  const double slack = tol::kSlopeRelative * std::fabs(b) + tol::depth(scene.maxDepth);
  const double lo = std::min(a, b) + c.units * r - slack, hi = std::max(a, b) + c.units * r + slack;
  double first = NAN;
  drawAndMeasure(scene, {true, c.factor, c.units}, [&](int x, int y, double measured) {
    ASSERT_GE(measured, lo) << "pixel " << x << "," << y << " m in [" << scene.mMin() << ", " << scene.mMax() << "]";
    ASSERT_LE(measured, hi) << "pixel " << x << "," << y << " m in [" << scene.mMin() << ", " << scene.mMax() << "]";
    // One offset per polygon: the same at every fragment (up to rounding).
    if (std::isnan(first)) first = measured;
    ASSERT_NEAR(measured, first, 2 * tol::depth(scene.maxDepth)) << "offset varies at " << x << "," << y;
  });
}

INSTANTIATE_TEST_SUITE_P(
    Planes, OffsetSlope,
    ::testing::Values(SlopeCase{0.6, 0.002, 0.0015, 2.0f, 0.0f},     // m in [0.002, 0.0025]
                      SlopeCase{0.6, 0.002, 0.0015, -2.0f, 0.0f},    // negative factor
                      SlopeCase{0.6, -0.001, 0.003, 1.5f, 4.0f},     // both terms
                      SlopeCase{0.9, -0.001, -0.0012, -3.0f, -8.0f}, // both negative
                      SlopeCase{0.3, 0.0011, -0.0009, 1.0f, 1.0f}));

// ---------------------------------------------------------------------------
// Only filled polygons with GL_POLYGON_OFFSET_FILL enabled are offset.
// ---------------------------------------------------------------------------

TEST(OffsetEnable, DisabledFillMeansNoOffset) {
  const OffsetScene scene(0.6, 0.002, 0.0015);
  drawAndMeasure(scene, {false, 4.0f, 1000.0f}, [&](int x, int y, double measured) {
    ASSERT_NEAR(measured, 0.0, tol::depth(scene.maxDepth)) << "pixel " << x << "," << y;
  });
}

// A NaN factor or units is no offset, never a NaN in the depth buffer
// (found by fuzz_raster: NaN passed the [0, 1] clamp).
TEST(OffsetEnable, NaNOffsetMeansNoOffset) {
  const OffsetScene scene(0.6, 0.002, 0.0015);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const PolygonOffset offset : {PolygonOffset{true, nan, 0.0f}, PolygonOffset{true, 1.0f, nan}}) {
    drawAndMeasure(scene, offset, [&](int x, int y, double measured) {
      ASSERT_NEAR(measured, 0.0, tol::depth(scene.maxDepth)) << "pixel " << x << "," << y;
    });
  }
}


// ---------------------------------------------------------------------------
// The offset depth is clamped to [0, 1] before the test and the write
// (ARB_depth_buffer_float's DEPTH_COMPONENT32F), in every span loop: here
// the depth-only loop (no color target, no shader, no stencil test), with
// strips one to five columns wide, which it takes as narrow windows, and
// wider ones, which it takes as spans.
// ---------------------------------------------------------------------------

TEST(OffsetClamp, DepthOnlyStripsOfEveryWidthClampToZeroAndOne) {
  constexpr int kStripsW = 60, kStripsH = 12;
  std::vector<glm::vec4> clip;
  const double zNdc = 0.5;  // window depth 0.75: r = 2^-24
  for (int x = 0, width = 1; x < kStripsW; x += width, width = width % 9 + 1) {
    const double x1 = std::min(x + width, kStripsW);
    for (auto [px, py] : {std::pair<double, double>{x, 0}, {x, kStripsH}, {x1, kStripsH}, {x, 0}, {x1, kStripsH},
                          {x1, 0}})
      clip.push_back(clipFromImage(px, py, zNdc, kStripsW, kStripsH));
  }
  for (const auto& [units, expected] : {std::pair{float(1 << 23), 1.0f}, {-float(1 << 24), 0.0f}}) {
    Rasterizer rast;
    Framebuffer fb = makeFramebuffer(kStripsW, kStripsH, 0);
    clearAll(rast, fb, glm::vec4(0.0f), 0.5f);
    RenderState s = depthRecordingState();
    s.polygonOffset = {true, 0.0f, units};  // 0.75 + units * 2^-24: 1.25 or -0.25
    drawTriangles(rast, fb, s, clip);
    for (int y = 0; y < kStripsH; ++y)
      for (int x = 0; x < kStripsW; ++x)
        ASSERT_EQ(depthAt(fb, x, y), expected) << "units " << units << ", pixel " << x << "," << y;
  }
}

}  // namespace
}  // namespace sl::raster::test
