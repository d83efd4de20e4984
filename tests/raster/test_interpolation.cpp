// Perspective-correct interpolation of varyings (GL 4.5 §14.6.1, eq. 14.9):
//   f = (l0 f0 / w0 + l1 f1 / w1 + l2 f2 / w2) / (l0 / w0 + l1 / w1 + l2 / w2)
// with l the window-space barycentrics of the pixel centre. That equals the
// clip-space barycentrics of the point seen through the centre
// (solveClipTriangle), so the analytic value at a centre is
// sum_k lclip_k f_k: e.g. the eye-space depth of that point, or the texture
// coordinate of a plane seen at an angle.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "raster_test_util.h"
#include "tolerances.h"

namespace sl::raster::test {
namespace {

constexpr int kW = 64, kH = 64;

// A vertex given by its (grid-aligned) image position and eye depth D > 0;
// its eye position is the point on the centre ray at z_eye = -D, so its clip
// position projects back onto the grid and snapping leaves it in place.
struct EyeVertex {
  FixedPoint image;
  double eyeDepth;
  glm::vec2 uv;
};

struct InterpScene {
  glm::dmat4 clipFromEye = glm::perspective(glm::radians(50.0), 1.0, 0.5, 100.0);
  std::vector<EyeVertex> vertices;  // 3 per triangle
  std::vector<glm::vec4> clip;
  std::vector<glm::dvec3> eye;
  std::vector<std::array<float, kMaxVaryings>> varyings;

  void build() {
    for (const EyeVertex& v : vertices) {
      const double xn = ndcXFromImage(double(v.image.x) / kFx, kW), yn = ndcYFromImage(double(v.image.y) / kFx, kH);
      const glm::dvec3 pEye(xn * v.eyeDepth / clipFromEye[0][0], yn * v.eyeDepth / clipFromEye[1][1], -v.eyeDepth);
      eye.push_back(pEye);
      clip.push_back(glm::vec4(clipFromEye * glm::dvec4(pEye, 1.0)));
      std::array<float, kMaxVaryings> a{};
      a[0] = float(v.eyeDepth);                   // eye-space depth
      a[1] = v.uv.x;                              // texture coordinates
      a[2] = v.uv.y;
      a[3] = float(pEye.x + 2.0 * pEye.y);        // an affine function of eye position
      for (int k = 4; k < kMaxVaryings; ++k) a[k] = float(0.25 * k - pEye.x * (k % 3) + 0.5 * pEye.z);
      varyings.push_back(a);
    }
  }
};

// Renders the scene with varyings `selected` routed to RGBA and compares
// every covered pixel with the analytic value.
void expectPerspectiveCorrect(const InterpScene& scene, std::array<int, 4> selected, int minPixels) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb);
  Geometry g;
  g.clip = scene.clip;
  g.varyings = scene.varyings;
  rast.draw(fb, makeDraw(RenderState{}, std::move(g),
                         [selected](const FragmentIn& in, FragmentOut& out) {
                           out.color[0] = glm::vec4(in.varyings[selected[0]], in.varyings[selected[1]],
                                                    in.varyings[selected[2]], in.varyings[selected[3]]);
                           return true;
                         },
                         kMaxVaryings));
  rast.finish();

  int checked = 0;
  for (size_t t = 0; t + 2 < scene.clip.size(); t += 3) {
    const std::array<FixedPoint, 3> image = {scene.vertices[t].image, scene.vertices[t + 1].image,
                                             scene.vertices[t + 2].image};
    const auto c = toDouble(scene.clip[t], scene.clip[t + 1], scene.clip[t + 2]);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        if (!coversTopLeft(image, x, y)) continue;
        const ClipHit hit = solveClipTriangle(c, ndcXFromImage(x + 0.5, kW), ndcYFromImage(y + 0.5, kH));
        ASSERT_TRUE(hit.valid);
        const glm::vec4 actual = colorAt(fb, x, y);
        for (int ch = 0; ch < 4; ++ch) {
          const int k = selected[ch];
          const double f0 = scene.varyings[t][k], f1 = scene.varyings[t + 1][k], f2 = scene.varyings[t + 2][k];
          const double expected = hit.l.x * f0 + hit.l.y * f1 + hit.l.z * f2;
          const double bound = tol::kVaryingRelative * std::max({std::fabs(f0), std::fabs(f1), std::fabs(f2)});
          ASSERT_NEAR(actual[ch], expected, bound) << "varying " << k << " at pixel " << x << "," << y;
        }
        ++checked;
      }
  }
  EXPECT_GE(checked, minPixels);
}

InterpScene floorSeenAtAnAngle() {
  // Eye depth from 1 to 10 across the triangle: affine interpolation would
  // be off by several units in eye depth at the centre.
  InterpScene s;
  s.vertices = {{fx(2, 0, 62, 0), 1.0, {0.0f, 0.0f}},
                {fx(62, 128, 60, 64), 4.0, {4.0f, 0.0f}},
                {fx(30, 32, 3, 200), 10.0, {0.0f, 4.0f}}};
  s.build();
  return s;
}

TEST(PerspectiveInterpolation, EyeDepthAndTextureCoordinates) {
  expectPerspectiveCorrect(floorSeenAtAnAngle(), {0, 1, 2, 3}, 1000);
}

TEST(PerspectiveInterpolation, AllSixteenVaryings) {
  const InterpScene s = floorSeenAtAnAngle();
  for (std::array<int, 4> sel : {std::array{4, 5, 6, 7}, std::array{8, 9, 10, 11}, std::array{12, 13, 14, 15}})
    expectPerspectiveCorrect(s, sel, 1000);
}

// A quad of two triangles of one plane: the texture coordinate is continuous
// across the shared diagonal and equals the plane's parameterisation.
TEST(PerspectiveInterpolation, TiltedQuadTwoTriangles) {
  InterpScene s;
  const EyeVertex a{fx(4, 0, 60, 0), 1.5, {0.0f, 0.0f}}, b{fx(60, 0, 60, 0), 1.5, {1.0f, 0.0f}};
  const EyeVertex c{fx(48, 0, 8, 0), 12.0, {1.0f, 1.0f}}, d{fx(16, 0, 8, 0), 12.0, {0.0f, 1.0f}};
  // The four points are coplanar (a trapezoid of a floor plane) only if the
  // eye positions are; check it so that the "one plane" claim holds.
  s.vertices = {a, b, c, a, c, d};
  s.build();
  const glm::dvec3 n = glm::cross(s.eye[1] - s.eye[0], s.eye[2] - s.eye[0]);
  EXPECT_NEAR(glm::dot(n, s.eye[5] - s.eye[0]) / glm::length(n), 0.0, 1e-9) << "test geometry is planar";
  expectPerspectiveCorrect(s, {0, 1, 2, 3}, 1500);
}

// With every w equal, perspective-correct equals affine interpolation.
TEST(PerspectiveInterpolation, EqualWIsAffine) {
  InterpScene s;
  s.vertices = {{fx(5, 0, 5, 0), 3.0, {0.0f, 1.0f}}, {fx(58, 0, 9, 0), 3.0, {1.0f, 0.5f}},
                {fx(12, 0, 59, 0), 3.0, {0.25f, 0.0f}}};
  s.build();
  expectPerspectiveCorrect(s, {0, 1, 2, 3}, 1000);
}

// A triangle with a vertex behind the eye is clipped at the near plane
// (stage 2). The polygon's new vertices take varyings interpolated in clip
// space from the stored vertices, so every covered pixel still has the value
// of the point of the triangle seen through its centre: the same
// clip-space barycentrics as the unclipped triangle's.
TEST(PerspectiveInterpolation, ClippedTriangleKeepsTheValuesOfItsPlane) {
  const glm::dmat4 clipFromEye = glm::perspective(glm::radians(50.0), 1.0, 0.5, 100.0);
  const std::array<glm::dvec3, 3> eye = {glm::dvec3(-1.5, -1.0, -2.0), glm::dvec3(1.5, -0.8, -2.5),
                                         glm::dvec3(0.2, 0.6, 1.0)};
  Geometry g;
  for (int k = 0; k < 3; ++k) {
    g.clip.push_back(glm::vec4(clipFromEye * glm::dvec4(eye[size_t(k)], 1.0)));
    std::array<float, kMaxVaryings> a{};
    a[0] = float(-eye[size_t(k)].z);                        // eye depth
    a[1] = float(eye[size_t(k)].x + 2.0 * eye[size_t(k)].y);  // an affine function of eye position
    g.varyings.push_back(a);
  }
  ASSERT_LT(g.clip[2].w, 0.0f) << "the third vertex is behind the eye";
  std::array<glm::dvec4, 3> stored;  // as the rasterizer has them: floats
  for (int k = 0; k < 3; ++k) stored[size_t(k)] = glm::dvec4(g.clip[size_t(k)]);
  const std::array<std::array<float, kMaxVaryings>, 3> values = {g.varyings[0], g.varyings[1], g.varyings[2]};

  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(kW, kH);
  clearAll(rast, fb);
  rast.draw(fb, makeDraw(RenderState{}, std::move(g),
                         [](const FragmentIn& in, FragmentOut& out) {
                           out.color[0] = glm::vec4(in.varyings[0], in.varyings[1], 0.0f, 1.0f);
                           return true;
                         },
                         2));
  rast.finish();

  int checked = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const glm::vec4 actual = colorAt(fb, x, y);
      if (actual.a != 1.0f) continue;  // not covered
      const ClipHit hit = solveClipTriangle(stored, ndcXFromImage(x + 0.5, kW), ndcYFromImage(y + 0.5, kH));
      ASSERT_TRUE(hit.valid);
      for (int ch = 0; ch < 2; ++ch) {
        const double f0 = values[0][size_t(ch)], f1 = values[1][size_t(ch)], f2 = values[2][size_t(ch)];
        const double expected = hit.l.x * f0 + hit.l.y * f1 + hit.l.z * f2;
        const double bound = tol::kClippedVaryingRelative * std::max({std::fabs(f0), std::fabs(f1), std::fabs(f2)});
        ASSERT_NEAR(actual[ch], expected, bound) << "varying " << ch << " at pixel " << x << "," << y;
      }
      ++checked;
    }
  EXPECT_GE(checked, 500);
}

// A triangle's vertices name where their varyings are in 31 bits (the 32nd
// marks a clipped polygon's vertex, stage3_setup.h): a draw of more vertices
// is refused when it is submitted, not drawn with the wrong varyings.
TEST(PerspectiveInterpolation, DrawRefusesVertexCountsPastTheVaryingIndex) {
  Rasterizer rast;
  Framebuffer fb = makeFramebuffer(8, 8, 1);
  DrawCall call = makeDraw(RenderState{}, Geometry{{{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}}, {}, {}, {}},
                           constantColorShader(glm::vec4(1.0f)));
  call.vertexCount = 0x80000000u;
  EXPECT_THROW(rast.draw(fb, std::move(call)), std::invalid_argument);
}

}  // namespace
}  // namespace sl::raster::test
