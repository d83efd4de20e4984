// The cube map: face selection and coordinates per GL 4.5 Table 8.19,
// seamless bilinear filtering across edges and corners (§8.13.1), the mip
// chain, the LOD clamp and the footprint LOD, and the face cameras that
// render one.
#include <gtest/gtest.h>

#include <cmath>

#include "box_room_scene.h"
#include "techniques/reflections/cube_map.h"
#include "technique_test_util.h"

namespace sl {
namespace {

// Float rounding of s = (sc / ma + 1) / 2 and of the bilinear weights.
constexpr float kCoordinateTolerance = 1e-6f;
constexpr float kSampleTolerance = 1e-5f;

enum Face { kPosX, kNegX, kPosY, kNegY, kPosZ, kNegZ };

// Table 8.19 typed out once more, independently of cube_map.cpp: the face
// of the major axis and (sc, tc, ma).
struct Expected {
  glm::vec3 direction;
  int face;
  float sc, tc, ma;
};

TEST(CubeMapFaces, SelectionFollowsTheGlTableOnTheAxes) {
  const Expected axes[] = {
      {{1, 0, 0}, kPosX, 0, 0, 1}, {{-1, 0, 0}, kNegX, 0, 0, 1}, {{0, 1, 0}, kPosY, 0, 0, 1},
      {{0, -1, 0}, kNegY, 0, 0, 1}, {{0, 0, 1}, kPosZ, 0, 0, 1}, {{0, 0, -1}, kNegZ, 0, 0, 1},
  };
  for (const Expected& e : axes) {
    const CubeFaceCoords c = selectCubeFace(e.direction);
    EXPECT_EQ(c.face, e.face);
    EXPECT_FLOAT_EQ(c.s, 0.5f);
    EXPECT_FLOAT_EQ(c.t, 0.5f);
  }
}

TEST(CubeMapFaces, SelectionAndCoordinatesFollowTheGlTableForMixedDirections) {
  // One direction per face, every component non-zero and distinct.
  const Expected mixed[] = {
      {{2.0f, 1.0f, -0.5f}, kPosX, 0.5f, -1.0f, 2.0f},     // sc = -rz, tc = -ry
      {{-2.0f, 0.5f, 1.5f}, kNegX, 1.5f, -0.5f, 2.0f},     // sc = +rz, tc = -ry
      {{0.5f, 3.0f, -1.0f}, kPosY, 0.5f, -1.0f, 3.0f},     // sc = +rx, tc = +rz
      {{0.5f, -0.9f, 0.2f}, kNegY, 0.5f, -0.2f, 0.9f},     // sc = +rx, tc = -rz
      {{-0.3f, 0.7f, 1.0f}, kPosZ, -0.3f, -0.7f, 1.0f},    // sc = +rx, tc = -ry
      {{0.25f, -0.5f, -1.0f}, kNegZ, -0.25f, 0.5f, 1.0f},  // sc = -rx, tc = -ry
  };
  for (const Expected& e : mixed) {
    const CubeFaceCoords c = selectCubeFace(e.direction);
    EXPECT_EQ(c.face, e.face) << e.direction.x << "," << e.direction.y << "," << e.direction.z;
    EXPECT_NEAR(c.s, 0.5f * (e.sc / e.ma + 1.0f), kCoordinateTolerance) << e.face;
    EXPECT_NEAR(c.t, 0.5f * (e.tc / e.ma + 1.0f), kCoordinateTolerance) << e.face;
  }
}

TEST(CubeMapFaces, TiesGoToXThenYAndZeroCountsAsPositive) {
  EXPECT_EQ(selectCubeFace({1, 1, 0}).face, kPosX);
  EXPECT_EQ(selectCubeFace({-1, 0, -1}).face, kNegX);
  EXPECT_EQ(selectCubeFace({0, -1, 1}).face, kNegY);
  EXPECT_EQ(selectCubeFace({1, -1, 1}).face, kPosX);
  EXPECT_EQ(selectCubeFace({-0.0f, 0, 0}).face, kPosX);
}

TEST(CubeMapFaces, FaceDirectionInvertsSelection) {
  for (int face = 0; face < kCubeFaceCount; ++face) {
    for (const glm::vec2 st : {glm::vec2(0.1f, 0.2f), glm::vec2(0.7f, 0.35f), glm::vec2(0.95f, 0.9f)}) {
      const CubeFaceCoords c = selectCubeFace(cubeFaceDirection(face, st.x, st.y));
      EXPECT_EQ(c.face, face);
      EXPECT_NEAR(c.s, st.x, kCoordinateTolerance);
      EXPECT_NEAR(c.t, st.y, kCoordinateTolerance);
    }
  }
}

// Six faces of one constant color each: face f is the color kFaceColor[f].
const std::array<glm::vec3, 6> kFaceColor{{
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}}};

CubeMap constantFaces(int size) {
  std::array<std::vector<glm::vec3>, kCubeFaceCount> faces;
  for (int f = 0; f < kCubeFaceCount; ++f) faces[size_t(f)].assign(size_t(size) * size_t(size), kFaceColor[size_t(f)]);
  return CubeMap(size, std::move(faces));
}

int faceOfAxis(const glm::vec3& axis) { return selectCubeFace(axis).face; }

void expectNear(const glm::vec3& actual, const glm::vec3& expected, float tolerance, const std::string& what) {
  EXPECT_NEAR(actual.r, expected.r, tolerance) << what;
  EXPECT_NEAR(actual.g, expected.g, tolerance) << what;
  EXPECT_NEAR(actual.b, expected.b, tolerance) << what;
}

TEST(CubeMapSeamless, ADirectionOnAnEdgeAveragesBothFaces) {
  const CubeMap cube = constantFaces(8);
  const glm::vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  int edges = 0;
  for (const glm::vec3& a : axes) {
    for (const glm::vec3& b : axes) {
      if (glm::dot(a, b) != 0.0f) continue;  // the 12 edges, each twice
      const glm::vec3 expected = 0.5f * (kFaceColor[size_t(faceOfAxis(a))] + kFaceColor[size_t(faceOfAxis(b))]);
      expectNear(cube.sampleLevel(a + b, 0), expected, kSampleTolerance, "edge " + std::to_string(edges));
      ++edges;
    }
  }
  EXPECT_EQ(edges, 24);
}

TEST(CubeMapSeamless, ADirectionOnACornerAveragesTheThreeFaces) {
  const CubeMap cube = constantFaces(8);
  for (const float x : {-1.0f, 1.0f}) {
    for (const float y : {-1.0f, 1.0f}) {
      for (const float z : {-1.0f, 1.0f}) {
        const glm::vec3 expected = (kFaceColor[size_t(faceOfAxis({x, 0, 0}))] +
                                    kFaceColor[size_t(faceOfAxis({0, y, 0}))] +
                                    kFaceColor[size_t(faceOfAxis({0, 0, z}))]) / 3.0f;
        expectNear(cube.sampleLevel({x, y, z}, 0), expected, kSampleTolerance, "corner");
      }
    }
  }
}

TEST(CubeMapSeamless, SamplingAcrossAnEdgeHasNoJump) {
  // From well inside +X to well inside +Z, 1/50 of a texel per step: the
  // color goes from +X's to +Z's over one texel around the edge, so no step
  // may change it by more than a few fiftieths of the difference. Clamping
  // at the face edge instead would jump by half the difference there.
  const int size = 8;
  const CubeMap cube = constantFaces(size);
  const glm::vec3 difference = kFaceColor[kPosZ] - kFaceColor[kPosX];
  const float steps = 400.0f;
  glm::vec3 previous = cube.sampleLevel({1.0f, 0.1f, 0.5f}, 0);
  expectNear(previous, kFaceColor[kPosX], kSampleTolerance, "start");
  float largestJump = 0.0f;
  for (int k = 1; k <= int(steps); ++k) {
    // z from 0.5 to 2 through the edge at z = 1; |d sc| per step <= 1.5 / 400.
    const glm::vec3 sample = cube.sampleLevel({1.0f, 0.1f, 0.5f + 1.5f * float(k) / steps}, 0);
    largestJump = std::max(largestJump, glm::length(sample - previous));
    previous = sample;
  }
  expectNear(previous, kFaceColor[kPosZ], kSampleTolerance, "end");
  // One texel is 0.25 in sc; a step is at most 1.5 / 400 = 0.015 texel ...
  // ... of sc on +X, 0.03 texel in s on +Z: 0.03 of the difference, doubled
  // for the non-linear map.
  EXPECT_LT(largestJump, 0.06f * glm::length(difference));
}

TEST(CubeMapMips, LevelSizesAndBoxFilter) {
  const int size = 8;
  std::array<std::vector<glm::vec3>, kCubeFaceCount> faces;
  for (int f = 0; f < kCubeFaceCount; ++f) {
    faces[size_t(f)].resize(size_t(size * size));
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) faces[size_t(f)][size_t(j * size + i)] = glm::vec3(float(i + 10 * j + 100 * f));
  }
  const CubeMap cube(size, std::move(faces));
  ASSERT_EQ(cube.levelCount(), 4);
  EXPECT_EQ(cube.size(0), 8);
  EXPECT_EQ(cube.size(1), 4);
  EXPECT_EQ(cube.size(2), 2);
  EXPECT_EQ(cube.size(3), 1);
  for (int f = 0; f < kCubeFaceCount; ++f) {
    // Level 1 texel (i, j): mean of i' in {2i, 2i+1}, j' in {2j, 2j+1}.
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        EXPECT_FLOAT_EQ(cube.texel(1, f, i, j).r, float(2 * i) + 0.5f + 10.0f * (float(2 * j) + 0.5f) + 100.0f * f);
    // Level 3: the face's mean, 3.5 + 35 + 100 f.
    EXPECT_FLOAT_EQ(cube.texel(3, f, 0, 0).g, 38.5f + 100.0f * f);
  }
}

// Faces of 2x2-texel checker blocks (0 and 1): level 1 is a one-texel
// checker, level 2 and above are 0.5 everywhere.
CubeMap checkerBlocks(int size) {
  std::array<std::vector<glm::vec3>, kCubeFaceCount> faces;
  for (auto& face : faces) {
    face.resize(size_t(size * size));
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) face[size_t(j * size + i)] = glm::vec3(float(((i / 2) + (j / 2)) % 2));
  }
  return CubeMap(size, std::move(faces));
}

TEST(CubeMapLod, BelowMinLodSamplesTheMinLodLevelExactly) {
  const CubeMap cube = checkerBlocks(16);
  // The centre of level-1 texel (5, 2) of +Y: a 1 in the level-1 checker.
  const glm::vec3 direction = cubeFaceDirection(kPosY, 5.5f / 8.0f, 2.5f / 8.0f);
  ASSERT_NEAR(cube.sampleLevel(direction, 1).r, 1.0f, kSampleTolerance);
  EXPECT_NEAR(cube.sampleLevel(direction, 2).r, 0.5f, kSampleTolerance);
  // The lecture's lod = max(min_lod, lod): below min_lod, exactly that level.
  EXPECT_EQ(cube.sampleLod(direction, 0.0f, 2.0f), cube.sampleLevel(direction, 2));
  EXPECT_EQ(cube.sampleLod(direction, -3.0f, 1.0f), cube.sampleLevel(direction, 1));
  EXPECT_EQ(cube.sampleLod(direction, 0.3f, 1.0f), cube.sampleLevel(direction, 1));
  // Without the clamp a finer level shows: trilinear between 0 and 1.
  EXPECT_EQ(cube.sampleLod(direction, 0.0f, 0.0f), cube.sampleLevel(direction, 0));
  EXPECT_NE(cube.sampleLod(direction, 0.0f, 0.0f).r, cube.sampleLod(direction, 0.0f, 2.0f).r);
  // Trilinear: halfway between level 1 (1) and level 2 (0.5).
  EXPECT_NEAR(cube.sampleLod(direction, 1.5f, 0.0f).r, 0.75f, kSampleTolerance);
  // Coarser than the last level clamps to it; a NaN lod takes min_lod.
  EXPECT_EQ(cube.sampleLod(direction, 99.0f, 0.0f), cube.sampleLevel(direction, cube.maxLevel()));
  EXPECT_EQ(cube.sampleLod(direction, std::nanf(""), 1.0f), cube.sampleLevel(direction, 1));
}

TEST(CubeMapLod, FootprintLodCountsTexelsOfTheFootprint) {
  const int size = 64;
  const CubeMap cube = constantFaces(size);
  // At a face's centre one texel spans 2 / size radians: 4 texels, level 2.
  EXPECT_NEAR(cube.footprintLod({0, 0, -1}, 4.0f * 2.0f / float(size)), 2.0f, 1e-5f);
  EXPECT_NEAR(cube.footprintLod({0, 1, 0}, 2.0f / float(size)), 0.0f, 1e-5f);
  // The angle between neighbouring texel centres is one texel, level ~0,
  // at the centre and near a corner (texels there span less angle).
  for (const glm::vec2 st : {glm::vec2(32.5f, 32.5f), glm::vec2(61.5f, 62.5f)}) {
    const glm::vec3 a = glm::normalize(cubeFaceDirection(kPosX, st.x / size, st.y / size));
    const glm::vec3 b = glm::normalize(cubeFaceDirection(kPosX, (st.x + 1.0f) / size, st.y / size));
    EXPECT_NEAR(cube.footprintLod(a, std::acos(glm::dot(a, b))), 0.0f, 0.2f) << st.x;
  }
  EXPECT_EQ(cube.footprintLod({1, 0, 0}, 0.0f), -std::numeric_limits<float>::infinity());
}

// Rendered from the centre of the box room, each face shows the wall of its
// axis, and the off-centre marker on each wall is found at the texel the GL
// rules select for the direction to it: a face flipped in s or t (a wrong
// up vector or row order) would put it at the mirrored texel.
TEST(CubeMapRender, FaceCamerasPutEachDirectionOnTheTexelTheGlRulesSelect) {
  const test::BoxRoom room(test::RoomMirror::None);
  const Technique* unshadowed = findTechnique("unshadowed");
  ASSERT_NE(unshadowed, nullptr);
  RenderContext context({2, 32});
  const FrameRequest request = test::smallRequest(room.scene, 64, 64);
  const int size = 32;
  const CubeMap cube = renderCubeMap(context, request, *unshadowed, unshadowed->parse(), room.centre, size, 0.01f);
  // The faces' framebuffer role prefix is set back afterwards.
  EXPECT_EQ(context.framebuffers.setRolePrefix(""), "");
  const auto nearest = [&](const glm::vec3& direction) {
    const CubeFaceCoords c = selectCubeFace(direction);
    return cube.texel(0, c.face, std::min(int(c.s * size), size - 1), std::min(int(c.t * size), size - 1));
  };
  for (int wall = 0; wall < 6; ++wall) {
    const int axis = wall / 2;
    glm::vec3 outward(0.0f), u(0.0f), v(0.0f);
    outward[axis] = wall % 2 == 0 ? 1.0f : -1.0f;
    u[(axis + 1) % 3] = 1.0f;
    v[(axis + 2) % 3] = 1.0f;
    // The face of the wall's axis shows its color at the centre.
    EXPECT_EQ(test::BoxRoom::wallOfColor(nearest(outward)), wall) << wall;
    EXPECT_EQ(selectCubeFace(outward).face, wall);
    // The marker: at +1.5 u + 1.5 v from the wall's centre; the wall color
    // at -1.5 u + 1.5 v and at +1.5 u - 1.5 v (s or t mirrored).
    const float toWall = axis == 1 ? 2.0f : 4.0f;
    const glm::vec3 marker = toWall * outward + 1.5f * u + 1.5f * v;
    EXPECT_EQ(test::BoxRoom::wallOfColor(nearest(marker)), 6) << "marker on wall " << wall;
    EXPECT_EQ(test::BoxRoom::wallOfColor(nearest(toWall * outward - 1.5f * u + 1.5f * v)), wall) << wall;
    EXPECT_EQ(test::BoxRoom::wallOfColor(nearest(toWall * outward + 1.5f * u - 1.5f * v)), wall) << wall;
  }
}

}  // namespace
}  // namespace sl
