// Fill rule (GL 4.5 §14.6.1 point sampling at pixel centres; tie-breaking by
// the top-left rule as Direct3D defines it in image space, y down).
//
// Stencil shadow volumes count how many faces cover each pixel, so a mesh of
// triangles sharing edges must cover every pixel centre of its interior
// exactly once: no gap, no double hit, even where edges and vertices pass
// exactly through pixel centres. Every mesh here is drawn with INCR_WRAP
// counting (both facings, no culling) and must give exactly 1 inside the
// union and 0 outside; centres on the outer boundary follow the top-left
// rule of the union's own edges.
//
// All vertices are on the 1/256 sub-pixel grid, so snapping is the identity
// and coverage is exactly predictable in integers (coversTopLeft).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "raster_test_util.h"

namespace sl::raster::test {
namespace {

struct Mesh {
  std::vector<FixedPoint> vertices;
  std::vector<uint32_t> indices;      // triangle list
  std::vector<FixedPoint> boundary;   // the union as a convex polygon (may list collinear points)
  size_t triangleCount() const { return indices.size() / 3; }
  std::array<FixedPoint, 3> triangle(size_t t) const {
    return {vertices[indices[3 * t]], vertices[indices[3 * t + 1]], vertices[indices[3 * t + 2]]};
  }
};

Mesh reversedWinding(Mesh m) {
  for (size_t t = 0; t < m.triangleCount(); ++t) std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
  return m;
}

// Coverage multiplicity predicted by the top-left rule, triangle by triangle.
std::vector<uint8_t> predictedCounts(const Mesh& m, int width, int height) {
  std::vector<uint8_t> counts(size_t(width) * height, 0);
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const auto tri = m.triangle(t);
    int64_t minX = INT64_MAX, maxX = INT64_MIN, minY = INT64_MAX, maxY = INT64_MIN;
    for (const FixedPoint& p : tri) {
      minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
      minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
    }
    const int x0 = std::max<int64_t>(0, int64_t(std::floor(double(minX) / kFx)) - 1);
    const int x1 = std::min<int64_t>(width - 1, int64_t(std::floor(double(maxX) / kFx)) + 1);
    const int y0 = std::max<int64_t>(0, int64_t(std::floor(double(minY) / kFx)) - 1);
    const int y1 = std::min<int64_t>(height - 1, int64_t(std::floor(double(maxY) / kFx)) + 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (coversTopLeft(tri, x, y)) ++counts[size_t(y) * width + x];
  }
  return counts;
}

Framebuffer makeStencilFramebuffer(int width, int height) {
  FramebufferDesc desc;
  desc.width = width;
  desc.height = height;
  desc.colorTargets = 0;
  desc.depth = false;
  return Framebuffer(desc);
}

void expectCoveredOnce(const Mesh& mesh, int width, int height, int minInside = 50) {
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const auto tri = mesh.triangle(t);
    ASSERT_NE(area2(tri[0], tri[1], tri[2]), 0) << "test mesh: degenerate triangle " << t;
  }
  // The expectation, checked against the union's own top-left coverage: this
  // validates the test mesh (a partition) and the reference rule together.
  const std::vector<uint8_t> expected = predictedCounts(mesh, width, height);
  int inside = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint8_t e = expected[size_t(y) * width + x];
      ASSERT_LE(e, 1) << "test mesh overlaps at " << x << "," << y;
      if (!mesh.boundary.empty()) {
        ASSERT_EQ(e, coversTopLeft(std::span<const FixedPoint>(mesh.boundary), fxCenter(x, y)) ? 1 : 0)
            << "test mesh is not a partition of its boundary at " << x << "," << y;
      }
      inside += e;
    }
  ASSERT_GE(inside, minInside) << "test mesh covers too little of the framebuffer";

  for (bool reverse : {false, true}) {
    Rasterizer rast;
    Framebuffer fb = makeStencilFramebuffer(width, height);
    clearAll(rast, fb);
    drawFixedMesh(rast, fb, countingState(), reverse ? reversedWinding(mesh).vertices : mesh.vertices,
                  reverse ? reversedWinding(mesh).indices : mesh.indices);
    EXPECT_TRUE(stencilEquals(fb, expected)) << (reverse ? "reversed winding" : "original winding");
  }
}

// ---------------------------------------------------------------------------
// Single triangles with analytic pixel sets.
// ---------------------------------------------------------------------------

Mesh singleTriangle(FixedPoint a, FixedPoint b, FixedPoint c) {
  Mesh m;
  m.vertices = {a, b, c};
  m.indices = {0, 1, 2};
  return m;
}

std::vector<uint8_t> analyticSet(int width, int height, auto predicate) {
  std::vector<uint8_t> s(size_t(width) * height, 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) s[size_t(y) * width + x] = predicate(x, y) ? 1 : 0;
  return s;
}

void expectExactSet(const Mesh& mesh, int width, int height, const std::vector<uint8_t>& expected) {
  ASSERT_TRUE(samePlane(predictedCounts(mesh, width, height), expected, width, height)) << "reference rule";
  for (bool reverse : {false, true}) {
    Rasterizer rast;
    Framebuffer fb = makeStencilFramebuffer(width, height);
    clearAll(rast, fb);
    const Mesh m = reverse ? reversedWinding(mesh) : mesh;
    drawFixedMesh(rast, fb, countingState(), m.vertices, m.indices);
    EXPECT_TRUE(stencilEquals(fb, expected)) << (reverse ? "reversed winding" : "original winding");
  }
}

// Legs on x = 2.5 (left edge) and y = 2.5 (top edge) through pixel centres:
// covered. Hypotenuse x + y = 13 is a right edge (interior to its upper
// left): centres on it (i + j = 12) are not covered.
TEST(FillRuleTopLeft, LeftAndTopEdgesThroughCentresAreCovered) {
  const Mesh m = singleTriangle(fx(2, 128, 2, 128), fx(2, 128, 10, 128), fx(10, 128, 2, 128));
  expectExactSet(m, 16, 16, analyticSet(16, 16, [](int i, int j) { return i >= 2 && j >= 2 && i + j <= 11; }));
}

// Legs on x = 10.5 (right edge) and y = 10.5 (bottom edge): not covered.
// Hypotenuse x + y = 13 is now a left edge: centres on it are covered.
TEST(FillRuleTopLeft, RightAndBottomEdgesThroughCentresAreNotCovered) {
  const Mesh m = singleTriangle(fx(10, 128, 10, 128), fx(10, 128, 2, 128), fx(2, 128, 10, 128));
  expectExactSet(m, 16, 16,
                 analyticSet(16, 16, [](int i, int j) { return i <= 9 && j <= 9 && i + j >= 12; }));
}

// A horizontal bottom edge and a vertex exactly on a pixel centre: the apex
// (6.5, 1.5) is on two non-horizontal edges, one left (covered side) and one
// right (uncovered): the apex centre is not covered. Interior rows follow
// |x - 6.5| < (y - 1.5) / 2 ... written here as the exact integer test.
TEST(FillRuleTopLeft, ApexOnPixelCentre) {
  // Apex (6.5, 1.5), base from (0.5, 13.5) to (12.5, 13.5): edges x - 6.5 = +-(y - 1.5) / 2.
  const Mesh m = singleTriangle(fx(6, 128, 1, 128), fx(0, 128, 13, 128), fx(12, 128, 13, 128));
  auto inside = [](int i, int j) {
    const int u = 2 * i + 1 - 13, v = 2 * j + 1 - 3;  // 2(x - 6.5), 2(y - 1.5) at the centre
    // Left edge (interior to its right): 2u >= -v covered on the line; right edge: 2u < v strictly;
    // bottom edge y = 13.5 (interior above): y < 13.5 strictly.
    return 2 * u >= -v && 2 * u < v && j + 0.5 < 13.5;
  };
  expectExactSet(m, 16, 16, analyticSet(16, 16, inside));
}

// ---------------------------------------------------------------------------
// Axis-aligned squares of two triangles: exactly the centres in [x0,x1) x [y0,y1).
// ---------------------------------------------------------------------------

struct SquareCase { FixedPoint min, max; };
class FillRuleSquare : public ::testing::TestWithParam<SquareCase> {};

TEST_P(FillRuleSquare, CoversHalfOpenRectangle) {
  const auto [lo, hi] = GetParam();
  constexpr int kW = 32, kH = 32;
  const auto expected = analyticSet(kW, kH, [&](int i, int j) {
    const int64_t cx = i * kFx + kFx / 2, cy = j * kFx + kFx / 2;
    return lo.x <= cx && cx < hi.x && lo.y <= cy && cy < hi.y;
  });
  const FixedPoint tl = lo, tr{hi.x, lo.y}, br = hi, bl{lo.x, hi.y};
  for (bool otherDiagonal : {false, true}) {
    Mesh m;
    m.vertices = {tl, tr, br, bl};
    m.indices = otherDiagonal ? std::vector<uint32_t>{0, 1, 3, 1, 2, 3} : std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    expectExactSet(m, kW, kH, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Squares, FillRuleSquare,
                         ::testing::Values(SquareCase{fx(3, 128, 5, 128), fx(10, 128, 12, 128)},   // half-integers
                                           SquareCase{fx(3, 64, 5, 200), fx(10, 192, 12, 1)},     // sub-pixel
                                           SquareCase{fx(0, 0, 0, 0), fx(32, 0, 32, 0)},          // whole target
                                           SquareCase{fx(7, 128, 7, 128), fx(8, 128, 8, 128)},    // one pixel
                                           SquareCase{fx(4, 127, 9, 129), fx(4, 129, 20, 0)}));   // thin column

// ---------------------------------------------------------------------------
// Snapping: vertices are snapped once by round-to-nearest to 1/256 pixel
// (conventions.h). A square's sides 0.6/256 px to the right of the centres of
// columns 4 and 10 snap to 1/256 px right of them: column 4 is then left of
// the left side (not covered) and column 10 inside (covered); sides
// 0.4/256 px right of the centres snap onto them, and the tie rule applies
// (left side covers column 4, right side does not cover column 10).
// Truncation or floor snapping would give the other answer in both cases.
// ---------------------------------------------------------------------------

TEST(FillRuleSnap, RoundToNearestSubPixel) {
  constexpr int kW = 16, kH = 16;
  for (double frac : {0.6, 0.4}) {
    const double x0 = 4.5 + frac / 256, x1 = 10.5 + frac / 256, y0 = 3.0, y1 = 12.0;
    std::vector<glm::vec4> clip;
    for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}})
      clip.push_back(clipFromImage(x, y, 0.0, kW, kH));
    Rasterizer rast;
    Framebuffer fb = makeStencilFramebuffer(kW, kH);
    clearAll(rast, fb);
    drawTriangles(rast, fb, countingState(), clip);
    const int firstColumn = frac > 0.5 ? 5 : 4, lastColumn = frac > 0.5 ? 10 : 9;
    EXPECT_TRUE(stencilEquals(fb, analyticSet(kW, kH, [&](int i, int j) {
                  return i >= firstColumn && i <= lastColumn && j >= 3 && j <= 11;
                }))) << "sides at +" << frac << "/256 px from the centres";
  }
}

// ---------------------------------------------------------------------------
// Fans around a centre.
// ---------------------------------------------------------------------------

Mesh fan(FixedPoint centre, const std::vector<FixedPoint>& ring) {
  Mesh m;
  m.vertices.push_back(centre);
  m.vertices.insert(m.vertices.end(), ring.begin(), ring.end());
  const uint32_t n = uint32_t(ring.size());
  for (uint32_t k = 0; k < n; ++k) m.indices.insert(m.indices.end(), {0, 1 + k, 1 + (k + 1) % n});
  m.boundary = ring;
  return m;
}

// Centre on a pixel centre; spokes horizontal, vertical and diagonal through
// pixel centres; the union is the square [16.5, 48.5]^2.
TEST(FillRuleMesh, FanAroundPixelCentreWithSpokesThroughCentres) {
  const FixedPoint c = fxCenter(32, 32);
  std::vector<FixedPoint> ring;
  for (auto [dx, dy] : {std::pair{-16, -16}, {0, -16}, {16, -16}, {16, 0}, {16, 16}, {0, 16}, {-16, 16}, {-16, 0}})
    ring.push_back({c.x + dx * kFx, c.y + dy * kFx});
  expectCoveredOnce(fan(c, ring), 64, 64, 900);
}

TEST(FillRuleMesh, FanOnCircleWithSubPixelCentre) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> sub(0, kFx - 1);
  for (int trial = 0; trial < 4; ++trial) {
    const FixedPoint c = fx(31, sub(rng), 33, sub(rng));
    std::vector<FixedPoint> ring;
    const int n = 11 + 6 * trial;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * std::numbers::pi * k / n + 0.1 * trial;
      ring.push_back({c.x + int64_t(std::lround(25.0 * kFx * std::cos(a))),
                      c.y + int64_t(std::lround(25.0 * kFx * std::sin(a)))});
    }
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    expectCoveredOnce(fan(c, ring), 64, 64, 1500);
  }
}

// ---------------------------------------------------------------------------
// Strips: two parallel rows of points zipped into triangles.
// ---------------------------------------------------------------------------

// Rows origin + a*u and origin + d + b*u (a, b integer positions, both rows
// from 0 to n), so the union is the parallelogram origin, origin + n u,
// origin + d + n u, origin + d.
Mesh zipStrip(FixedPoint origin, FixedPoint u, FixedPoint d, const std::vector<int>& top, const std::vector<int>& bottom) {
  Mesh m;
  for (int a : top) m.vertices.push_back({origin.x + a * u.x, origin.y + a * u.y});
  for (int b : bottom) m.vertices.push_back({origin.x + d.x + b * u.x, origin.y + d.y + b * u.y});
  const uint32_t nt = uint32_t(top.size()), nb = uint32_t(bottom.size());
  uint32_t i = 0, j = 0;
  while (i + 1 < nt || j + 1 < nb) {
    const bool advanceTop = j + 1 == nb || (i + 1 < nt && top[i + 1] <= bottom[j + 1]);
    if (advanceTop) {
      m.indices.insert(m.indices.end(), {i, nt + j, i + 1});
      ++i;
    } else {
      m.indices.insert(m.indices.end(), {i, nt + j, nt + j + 1});
      ++j;
    }
  }
  m.boundary = {m.vertices[0], m.vertices[nt - 1], m.vertices[nt + nb - 1], m.vertices[nt]};
  return m;
}

TEST(FillRuleMesh, SlantedStripThroughPixelCentres) {
  // Rows step by (2, 1) pixels from a pixel centre: edges pass through centres.
  const Mesh m = zipStrip(fxCenter(3, 4), {2 * kFx, 1 * kFx}, {-2 * kFx, 20 * kFx},
                          {0, 1, 2, 3, 5, 6, 7, 9, 10, 12, 13, 14, 15, 18, 20, 21, 24},
                          {0, 2, 3, 4, 6, 8, 11, 12, 13, 16, 17, 19, 22, 23, 24});
  expectCoveredOnce(m, 64, 64, 600);
}

TEST(FillRuleMesh, StripWithSubPixelStep) {
  const Mesh m = zipStrip(fx(5, 77, 50, 201), {37, -11}, {3 * kFx + 45, -40 * kFx - 3},
                          {0, 3, 4, 9, 11, 17, 20, 26, 29, 33, 40, 41, 44, 50},
                          {0, 1, 6, 10, 13, 14, 22, 27, 28, 35, 38, 47, 50});
  expectCoveredOnce(m, 64, 64, 250);
}

// ---------------------------------------------------------------------------
// Regular and jittered grids.
// ---------------------------------------------------------------------------

// nx x ny cells of size (sx, sy) from origin; each cell split along a
// diagonal that alternates in a checkerboard. Interior vertices are jittered
// by up to `jitter` (fixed units) per axis, boundary vertices only along
// their side, so the union stays the rectangle. A jitter of at most 1/8 of
// the spacing keeps every cell convex, so both diagonals are valid splits.
Mesh grid(FixedPoint origin, int64_t sx, int64_t sy, int nx, int ny, int64_t jitter, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> j(-jitter, jitter);
  Mesh m;
  for (int y = 0; y <= ny; ++y)
    for (int x = 0; x <= nx; ++x) {
      FixedPoint p{origin.x + x * sx, origin.y + y * sy};
      const bool sideX = x == 0 || x == nx, sideY = y == 0 || y == ny;
      if (jitter > 0) {
        if (!sideX) p.x += j(rng);
        if (!sideY) p.y += j(rng);
      }
      m.vertices.push_back(p);
    }
  auto at = [&](int x, int y) { return uint32_t(y * (nx + 1) + x); };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const uint32_t a = at(x, y), b = at(x + 1, y), c = at(x + 1, y + 1), d = at(x, y + 1);
      if ((x + y) % 2 == 0) m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      else m.indices.insert(m.indices.end(), {a, b, d, b, c, d});
    }
  m.boundary = {origin, {origin.x + nx * sx, origin.y}, {origin.x + nx * sx, origin.y + ny * sy}, {origin.x, origin.y + ny * sy}};
  return m;
}

TEST(FillRuleMesh, GridWithVerticesOnPixelCentres) {
  expectCoveredOnce(grid(fxCenter(4, 4), 3 * kFx, 3 * kFx, 18, 18, 0, 1), 64, 64, 2500);
}

TEST(FillRuleMesh, GridWithUnitCellsOnPixelCentres) {
  // Every vertex is a pixel centre and every edge, diagonals included,
  // passes through the centres of its cell corners.
  expectCoveredOnce(grid(fxCenter(2, 3), kFx, kFx, 27, 21, 0, 2), 32, 32, 500);
}

TEST(FillRuleMesh, GridWithSubPixelSpacing) {
  expectCoveredOnce(grid(fx(1, 37, 2, 211), 2 * kFx + 179, 3 * kFx + 5, 22, 19, 0, 3), 64, 64, 2500);
}

TEST(FillRuleMesh, JitteredGrid) {
  for (uint32_t seed : {7u, 8u, 9u}) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    expectCoveredOnce(grid(fx(2, 100, 1, 50), 4 * kFx + 31, 4 * kFx + 77, 14, 14, kFx / 2, seed), 64, 64, 2500);
  }
}

// ---------------------------------------------------------------------------
// Random triangulations of a square: insert random points one by one, each
// splitting the triangle that strictly contains it into three.
// ---------------------------------------------------------------------------

Mesh randomTriangulation(FixedPoint lo, FixedPoint hi, int points, uint32_t seed, bool snapSomeToCentres) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> rx(lo.x + 1, hi.x - 1), ry(lo.y + 1, hi.y - 1);
  std::bernoulli_distribution toCentre(0.3);
  Mesh m;
  m.vertices = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
  m.boundary = m.vertices;
  std::vector<std::array<uint32_t, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
  for (int k = 0; k < points; ++k) {
    FixedPoint p{rx(rng), ry(rng)};
    if (snapSomeToCentres && toCentre(rng)) {
      p = {(p.x / kFx) * kFx + kFx / 2, (p.y / kFx) * kFx + kFx / 2};
      if (p.x <= lo.x || p.x >= hi.x || p.y <= lo.y || p.y >= hi.y) continue;
    }
    for (size_t t = 0; t < tris.size(); ++t) {
      const auto [a, b, c] = tris[t];
      const int64_t s0 = area2(m.vertices[a], m.vertices[b], p), s1 = area2(m.vertices[b], m.vertices[c], p),
                    s2 = area2(m.vertices[c], m.vertices[a], p);
      const bool strictlyInside = (s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0);
      if (!strictlyInside) continue;
      const uint32_t pi = uint32_t(m.vertices.size());
      m.vertices.push_back(p);
      tris[t] = {a, b, pi};
      tris.push_back({b, c, pi});
      tris.push_back({c, a, pi});
      break;
    }
  }
  for (const auto& t : tris) m.indices.insert(m.indices.end(), t.begin(), t.end());
  return m;
}

class FillRuleRandom : public ::testing::TestWithParam<uint32_t> {};

TEST_P(FillRuleRandom, TriangulatedSquareSubPixelVertices) {
  const Mesh m = randomTriangulation(fx(3, 70, 4, 190), fx(60, 10, 59, 250), 300, GetParam(), false);
  ASSERT_GT(m.triangleCount(), 400u);
  expectCoveredOnce(m, 64, 64, 2800);
}

TEST_P(FillRuleRandom, TriangulatedSquareVerticesOnCentres) {
  const Mesh m = randomTriangulation(fxCenter(2, 3), fxCenter(61, 62), 300, GetParam() + 100, true);
  expectCoveredOnce(m, 64, 64, 3000);
}

// Partly outside the framebuffer on the top-left: clipping to the target
// must not change which centres inside it are covered.
TEST_P(FillRuleRandom, TriangulatedSquareStraddlingTheBorder) {
  const Mesh m = randomTriangulation(fx(-10, 64, -5, 128), fx(20, 128, 30, 192), 200, GetParam() + 200, true);
  expectCoveredOnce(m, 64, 64, 500);
}

INSTANTIATE_TEST_SUITE_P(Seeds, FillRuleRandom, ::testing::Values(1u, 2u, 3u, 4u));

// ---------------------------------------------------------------------------
// Far from the origin: large fixed-point coordinates (up to 2^22 sub-pixel
// units, within the guard band), where edge-function products are large.
// ---------------------------------------------------------------------------

TEST(FillRuleFar, MeshNearTheRightEndOfAWideTarget) {
  // 16384 x 64; the square runs past the right border (x up to 16420).
  const Mesh m = randomTriangulation(fx(16300, 128, 3, 192), fx(16420, 64, 60, 128), 400, 77, true);
  expectCoveredOnce(m, kMaxFramebufferSide, 64, 3000);
}

TEST(FillRuleFar, MeshNearTheBottomOfATallTarget) {
  const Mesh m = randomTriangulation(fx(4, 32, 16320, 128), fx(61, 128, 16400, 16), 400, 78, true);
  expectCoveredOnce(m, 64, kMaxFramebufferSide, 3000);
}

TEST(FillRuleFar, GridFarFromOriginOnPixelCentres) {
  expectCoveredOnce(grid(fxCenter(16330, 2), 2 * kFx, 3 * kFx, 26, 20, 0, 5), kMaxFramebufferSide, 64, 2000);
}

}  // namespace
}  // namespace sl::raster::test
