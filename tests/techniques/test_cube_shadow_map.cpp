// cube-shadow-map: GL's face selection table, the faces' views against it,
// and a point light in the middle of a closed room with an occluder towards
// every wall: shadows in all six directions, none of them broken along the
// faces' seams (judged by an exact CPU ray test and by the Embree truth);
// the 2D path for other lights; determinism; refusals.
#include <cstring>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/cube_shadow_map.h"
#include "technique_test_util.h"

namespace sl {
namespace {

const Technique& cubeShadowMap() { return *findTechnique("cube-shadow-map"); }

// OpenGL 4.5 Table 8.19 by hand, for directions chosen so that each row is
// used: (r, face, s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2).
TEST(CubeShadowMap, FaceSelectionFollowsTheGlTable) {
  struct Row {
    glm::vec3 r;
    CubeFace face;
    float s, t;
  };
  const Row rows[] = {
      // The six axes: the middle of each face.
      {{1, 0, 0}, CubeFace::PositiveX, 0.5f, 0.5f},
      {{-1, 0, 0}, CubeFace::NegativeX, 0.5f, 0.5f},
      {{0, 1, 0}, CubeFace::PositiveY, 0.5f, 0.5f},
      {{0, -1, 0}, CubeFace::NegativeY, 0.5f, 0.5f},
      {{0, 0, 1}, CubeFace::PositiveZ, 0.5f, 0.5f},
      {{0, 0, -1}, CubeFace::NegativeZ, 0.5f, 0.5f},
      // +X: sc = -rz, tc = -ry.   (2, 1, 0.5): s = (-0.25 + 1)/2, t = (-0.5 + 1)/2
      {{2, 1, 0.5f}, CubeFace::PositiveX, 0.375f, 0.25f},
      // -X: sc = rz, tc = -ry.    (-2, 1, 0.5): s = (0.25 + 1)/2, t = (-0.5 + 1)/2
      {{-2, 1, 0.5f}, CubeFace::NegativeX, 0.625f, 0.25f},
      // +Y: sc = rx, tc = rz.     (0.5, 2, -1): s = (0.25 + 1)/2, t = (-0.5 + 1)/2
      {{0.5f, 2, -1}, CubeFace::PositiveY, 0.625f, 0.25f},
      // -Y: sc = rx, tc = -rz.    (0.5, -2, -1): s = (0.25 + 1)/2, t = (0.5 + 1)/2
      {{0.5f, -2, -1}, CubeFace::NegativeY, 0.625f, 0.75f},
      // +Z: sc = rx, tc = -ry.    (-1, 0.5, 2): s = (-0.5 + 1)/2, t = (-0.25 + 1)/2
      {{-1, 0.5f, 2}, CubeFace::PositiveZ, 0.25f, 0.375f},
      // -Z: sc = -rx, tc = -ry.   (-1, 0.5, -2): s = (0.5 + 1)/2, t = (-0.25 + 1)/2
      {{-1, 0.5f, -2}, CubeFace::NegativeZ, 0.75f, 0.375f},
      // Face corners, where |ma| ties: this implementation's rule, x before
      // y before z (GL leaves ties to the implementation).
      {{1, 1, 1}, CubeFace::PositiveX, 0.0f, 0.0f},
      {{-1, -1, -1}, CubeFace::NegativeX, 0.0f, 1.0f},
      {{0.5f, -3, 3}, CubeFace::NegativeY, 0.5833333f, 0.0f},
      {{0, 1, -1}, CubeFace::PositiveY, 0.5f, 0.0f},
  };
  for (const Row& row : rows) {
    const CubeCoordinates at = cubeCoordinates(row.r);
    EXPECT_EQ(int(at.face), int(row.face)) << row.r.x << "," << row.r.y << "," << row.r.z;
    EXPECT_NEAR(at.s, row.s, 1e-6f) << row.r.x << "," << row.r.y << "," << row.r.z;
    EXPECT_NEAR(at.t, row.t, 1e-6f) << row.r.x << "," << row.r.y << "," << row.r.z;
    EXPECT_FLOAT_EQ(at.majorAxis, std::max({std::abs(row.r.x), std::abs(row.r.y), std::abs(row.r.z)}));
  }
  EXPECT_EQ(cubeCoordinates(glm::vec3(0.0f)).majorAxis, 0.0f);  // no face at the centre
}

// What the faces' passes draw is what the lookup reads: a point's window
// position in its face's view is (s, 1 - t) * size, and its depth grows with
// its distance along the face's axis.
TEST(CubeShadowMap, FaceViewsPutEveryDirectionWhereTheTableReadsIt) {
  const glm::vec3 light(1.0f, 2.0f, -3.0f);
  const int size = 256;
  uint32_t state = 12345;
  const auto uniform = [&state] {
    state = state * 1664525u + 1013904223u;
    return float(state >> 8) * 0x1p-24f * 2.0f - 1.0f;
  };
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 r(uniform(), uniform(), uniform());
    const CubeCoordinates at = cubeCoordinates(r);
    const LightView view = cubeFaceView(light, at.face, 0.05f, 20.0f, size);
    float previousDepth = -2.0f;
    for (float scale : {0.5f, 2.0f, 8.0f}) {
      const std::optional<MapPoint> point = toMap(view, size, light + r * scale);
      ASSERT_TRUE(point) << i;
      EXPECT_NEAR(point->x, at.s * float(size), 2e-3f) << i;
      EXPECT_NEAR(point->y, (1.0f - at.t) * float(size), 2e-3f) << i;
      EXPECT_GT(point->depth, previousDepth);
      previousDepth = point->depth;
    }
  }
}

// A closed room 12 x 6 x 8 (inward faces) around a point light at its
// centre, a small box halfway towards each wall (off its axis) and one on the diagonal
// towards +X+Y, whose shadow falls on the ceiling across the seam of the +X
// and +Y faces. The room is not a cube, so the faces' seams cross the
// ceiling, floor and z walls instead of running along the room's edges.
const glm::vec3 kRoomHalf(6.0f, 3.0f, 4.0f);
constexpr int kWallCount = 6;  // meshes 0..5: +X, -X, +Y, -Y, +Z, -Z walls

// The face of an axis-aligned box on `axis` (0, 1, 2) at side `sign`, as a
// quad whose normal points out of the box (or into it).
void addBoxSide(MeshInstance& mesh, const glm::vec3& centre, const glm::vec3& half, int axis, float sign,
                bool outward) {
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  glm::vec3 e1(0.0f), e2(0.0f), n(0.0f);
  e1[a1] = 2.0f * half[a1];
  e2[a2] = 2.0f * half[a2];
  n[axis] = sign;
  const glm::vec3 corner = centre + n * half[axis] - 0.5f * e1 - 0.5f * e2;
  // Counter-clockwise seen from the side the normal points to.
  const bool normalAlongAxis = outward == (sign > 0.0f);  // cross(e1, e2) points along +axis
  const glm::vec3 u = normalAlongAxis ? e1 : e2, v = normalAlongAxis ? e2 : e1;
  const glm::vec3 normal = glm::normalize(glm::cross(u, v));
  const uint32_t base = uint32_t(mesh.positions.size());
  for (const glm::vec3& p : {corner, corner + u, corner + u + v, corner + v}) {
    mesh.positions.push_back(p);
    mesh.normals.push_back(normal);
  }
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
}

Scene closedRoom() {
  Scene scene;
  for (int wall = 0; wall < kWallCount; ++wall) {
    MeshInstance mesh;
    mesh.name = "wall" + std::to_string(wall);
    addBoxSide(mesh, glm::vec3(0.0f), kRoomHalf, wall / 2, wall % 2 == 0 ? 1.0f : -1.0f, false);
    scene.meshes.push_back(mesh);
  }
  const auto box = [&scene](const std::string& name, const glm::vec3& centre, float half) {
    MeshInstance mesh;
    mesh.name = name;
    for (int side = 0; side < 6; ++side)
      addBoxSide(mesh, centre, glm::vec3(half), side / 2, side % 2 == 0 ? 1.0f : -1.0f, true);
    scene.meshes.push_back(mesh);
  };
  for (int wall = 0; wall < kWallCount; ++wall) {
    // Off the axis, so that a face drawn mirrored or turned would misplace
    // the shadow.
    const int axis = wall / 2;
    glm::vec3 centre(0.0f);
    centre[axis] = (wall % 2 == 0 ? 0.5f : -0.5f) * kRoomHalf[axis];
    centre[(axis + 1) % 3] = 0.3f;
    centre[(axis + 2) % 3] = -0.5f;
    box("occluder" + std::to_string(wall), centre, 0.25f);
  }
  box("seam_occluder", {1.5f, 1.5f, 0.3f}, 0.2f);
  Light lamp;
  lamp.type = Light::Type::Point;
  lamp.name = "lamp";
  lamp.position = glm::vec3(0.0f);
  scene.lights = {lamp};
  scene.updateBounds();
  return scene;
}

struct RoomCube {
  Scene scene = closedRoom();
  DepthBias bias;
  CubeDepthMap cube;
};

RoomCube renderRoomCube(int size) {
  RoomCube room;
  const ParameterSet defaults = cubeShadowMap().parse();
  room.bias = depthBiasFrom(defaults);
  RenderContext context({2, 32});
  const std::vector<DrawItem> items = makeDrawList(room.scene);
  renderCubeDepthMap(context, items, room.scene, room.scene.lights[0], size, lightPassState(room.bias), false,
                     room.cube);
  return room;
}

// The point on wall `wall` at (u, v) of its two in-plane axes.
glm::vec3 wallPoint(int wall, float u, float v) {
  const int axis = wall / 2;
  glm::vec3 p(0.0f);
  p[axis] = (wall % 2 == 0 ? 1.0f : -1.0f) * kRoomHalf[axis];
  p[(axis + 1) % 3] = u;
  p[(axis + 2) % 3] = v;
  return p;
}

glm::vec3 wallNormal(int wall) {
  glm::vec3 n(0.0f);
  n[wall / 2] = wall % 2 == 0 ? -1.0f : 1.0f;  // inward
  return n;
}

// A grid of points on one wall: uv0 + i * stepU + j * stepV (in the wall's
// two in-plane coordinates), i < countU, j < countV.
struct WallGrid {
  glm::vec2 uv0{0.0f}, stepU{0.0f}, stepV{0.0f};
  int countU = 0, countV = 0;
};

// Compares the cube with the exact ray test on a grid of one wall. A point
// within `margin` grid steps of a true shadow edge (the ray test differs
// there) is left out, as is the grid's border that wide: the map's texels
// move an edge by about a texel.
struct WallCheck {
  int truthShadowed = 0, agreeShadowed = 0, checked = 0, disagree = 0;
};
WallCheck checkWallGrid(const RoomCube& room, int wall, const WallGrid& grid, int margin) {
  const Light& lamp = room.scene.lights[0];
  const auto uvAt = [&](int i, int j) { return grid.uv0 + float(i) * grid.stepU + float(j) * grid.stepV; };
  std::vector<uint8_t> truth(size_t(grid.countU) * size_t(grid.countV));
  for (int j = 0; j < grid.countV; ++j)
    for (int i = 0; i < grid.countU; ++i) {
      const glm::vec2 uv = uvAt(i, j);
      truth[size_t(j) * size_t(grid.countU) + size_t(i)] =
          test::occluded(room.scene, wallPoint(wall, uv.x, uv.y), lamp, wall);
    }
  WallCheck check;
  for (int j = margin; j < grid.countV - margin; ++j)
    for (int i = margin; i < grid.countU - margin; ++i) {
      const bool shadowed = truth[size_t(j) * size_t(grid.countU) + size_t(i)];
      bool nearEdge = false;
      for (int dj = -margin; dj <= margin; ++dj)
        for (int di = -margin; di <= margin; ++di)
          nearEdge |= shadowed != bool(truth[size_t(j + dj) * size_t(grid.countU) + size_t(i + di)]);
      if (nearEdge) continue;
      const glm::vec2 uv = uvAt(i, j);
      const ShadowSample sample =
          cubeShadowTest(room.cube, lamp, wallPoint(wall, uv.x, uv.y), wallNormal(wall), room.bias);
      ++check.checked;
      check.truthShadowed += shadowed;
      check.agreeShadowed += shadowed && sample.visibility == 0.0f;
      check.disagree += shadowed != (sample.visibility == 0.0f);
    }
  return check;
}

// The in-plane extent of wall `wall`: its two axes' half sizes.
glm::vec2 wallHalf(int wall) {
  const int axis = wall / 2;
  return {kRoomHalf[(axis + 1) % 3], kRoomHalf[(axis + 2) % 3]};
}

TEST(CubeShadowMap, PointLightShadowsInAllSixDirections) {
  const RoomCube room = renderRoomCube(512);
  for (int wall = 0; wall < kWallCount; ++wall) {
    // Points over the whole wall, 0.05 apart.
    const float step = 0.05f;
    const glm::vec2 half = wallHalf(wall);
    const WallGrid grid{-half + 0.5f * step, {step, 0.0f}, {0.0f, step}, int(2.0f * half.x / step),
                        int(2.0f * half.y / step)};
    const WallCheck check = checkWallGrid(room, wall, grid, 1);
    // Every wall has its occluder's shadow (a 0.5 box halfway: a spot over
    // 1 x 1, some 400 grid points once its edge is left out), and the cube
    // agrees everywhere off the shadows' edges.
    EXPECT_GT(check.truthShadowed, 300) << "wall " << wall;
    EXPECT_EQ(check.agreeShadowed, check.truthShadowed) << "wall " << wall;
    EXPECT_EQ(check.disagree, 0) << "wall " << wall;
    EXPECT_GT(check.checked, grid.countU * grid.countV * 9 / 10) << "wall " << wall;
  }
}

// Seams: on the ceiling, floor and z walls, where the faces meet (|rx| =
// |ry|, |ry| = |rz|, |rx| = |rz| for the light at the origin), points on
// the boundary and up to 3 texels either side of it are judged like any
// other: no error beyond a shadow's own edge (2 texels of margin: seen from
// the neighbouring face a texel covers up to about twice that on the wall).
// The seam occluder's shadow crosses the +X/+Y seam on the ceiling: it must
// come out whole.
TEST(CubeShadowMap, NoSeamsWhereTheFacesMeet) {
  const int size = 512, margin = 2;
  const RoomCube room = renderRoomCube(size);
  int seamShadowed = 0;
  for (int wall : {2, 3, 4, 5}) {
    const float distance = kRoomHalf[wall / 2];
    const float texel = 2.0f * distance / float(size), along = 0.02f;
    const glm::vec2 half = wallHalf(wall);
    // Every seam on this wall: an in-plane coordinate equal to +-distance,
    // crossed by 2 (3 + margin) + 1 columns a texel apart.
    const int across = 2 * (3 + margin) + 1;
    WallCheck check;
    for (float sign : {-1.0f, 1.0f}) {
      std::vector<WallGrid> seams;
      if (half.x > distance)
        seams.push_back({{sign * distance - float(across / 2) * texel, -half.y + along}, {texel, 0.0f}, {0.0f, along},
                         across, int(2.0f * half.y / along) - 1});
      if (half.y > distance)
        seams.push_back({{-half.x + along, sign * distance - float(across / 2) * texel}, {0.0f, texel}, {along, 0.0f},
                         across, int(2.0f * half.x / along) - 1});
      for (const WallGrid& seam : seams) {
        const WallCheck c = checkWallGrid(room, wall, seam, margin);
        check.checked += c.checked;
        check.disagree += c.disagree;
        check.agreeShadowed += c.agreeShadowed;
      }
    }
    EXPECT_GT(check.checked, 1000) << "wall " << wall;
    EXPECT_EQ(check.disagree, 0) << "wall " << wall;
    if (wall == 2) seamShadowed = check.agreeShadowed;
  }
  EXPECT_GT(seamShadowed, 100);  // the seam occluder's shadow, on both faces
}

// Two cameras in opposite corners see all six walls; the technique's frame
// is judged against the Embree truth.
TEST(CubeShadowMap, RoomJudgedAgainstTheTruthWithCasters) {
  const Scene scene = closedRoom();
  const truth::GroundTruth groundTruth(scene);
  RenderContext context({2, 32});
  std::array<int64_t, kWallCount> shadowedOnWall{};
  for (float corner : {1.0f, -1.0f}) {
    FrameRequest request;
    request.scene = &scene;
    request.camera.eye = -0.9f * corner * kRoomHalf;
    request.camera.target = corner * kRoomHalf;
    request.camera.fovYDegrees = 100.0f;
    request.camera.nearPlane = 0.05f;
    request.camera.farPlane = 50.0f;
    request.lights = scene.lights;
    request.width = 160;
    request.height = 100;
    request.recordShadowCasters = true;
    const Frame frame = cubeShadowMap().render(context, request, cubeShadowMap().parse({"size=512"}));
    const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
    report::ClassifyOptions options;
    options.contactDistance = report::contactDistanceFor(scene);
    const report::Classification judged = report::classify(frame, truth, request.lights, options);
    EXPECT_GT(judged.counts.counted, 10000);
    // The few false pixels lie along shadow edges (texel aliasing).
    EXPECT_LT(judged.counts.falsePercent(), 1.0) << corner;
    EXPECT_EQ(judged.counts.bias(), 0) << corner;
    int64_t casterRight = 0, bothShadowed = 0;
    for (size_t p = 0; p < frame.visibility.size(); ++p) {
      if (frame.visibility[p] != 0.0f || truth.visibility[p] != 0.0f) continue;
      ++bothShadowed;
      casterRight += frame.shadowCaster[p] == truth.blockerMesh[p];
      if (frame.meshId[p] < kWallCount) ++shadowedOnWall[size_t(frame.meshId[p])];
    }
    EXPECT_GE(casterRight, bothShadowed * 99 / 100);
  }
  // A spot of about 1 x 1 at 8 to 11 from the camera, with pixels of 0.2
  // to 0.3 there: some 15 to 30 pixels on each wall.
  for (int wall = 0; wall < kWallCount; ++wall) EXPECT_GE(shadowedOnWall[size_t(wall)], 15) << "wall " << wall;
}

TEST(CubeShadowMap, OtherLightsTakeShadowMapsTwoDimensionalPath) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  Light spot;
  spot.type = Light::Type::Spot;
  spot.position = {-2.0f, 6.0f, 4.0f};
  spot.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.5f));
  spot.outerConeAngle = 0.7f;
  scene.lights.push_back(spot);
  const FrameRequest request = test::smallRequest(scene, 120, 80);
  RenderContext context({2, 32});
  const Technique& shadowMap = *findTechnique("shadow-map");
  const Frame cube = cubeShadowMap().render(context, request, cubeShadowMap().parse({"size=1024"}));
  const Frame flat = shadowMap.render(context, request, shadowMap.parse({"size=1024"}));
  const size_t lights = scene.lights.size();
  int64_t differentForPoint = 0;
  for (size_t p = 0; p < cube.visibility.size() / lights; ++p) {
    for (size_t l = 0; l < lights; ++l) {
      if (scene.lights[l].type == Light::Type::Point) {
        differentForPoint += cube.visibility[p * lights + l] != flat.visibility[p * lights + l];
      } else {
        ASSERT_EQ(cube.visibility[p * lights + l], flat.visibility[p * lights + l]) << p << " light " << l;
      }
    }
  }
  EXPECT_GT(differentForPoint, 0);  // the lamp does get a cube
}

TEST(CubeShadowMap, IdenticalForOneAndThreeThreads) {
  const Scene scene = closedRoom();
  FrameRequest request;
  request.scene = &scene;
  request.camera.eye = -0.9f * kRoomHalf;
  request.camera.target = kRoomHalf;
  request.camera.fovYDegrees = 100.0f;
  request.lights = scene.lights;
  request.width = 120;
  request.height = 80;
  request.recordShadowCasters = true;
  RenderContext one({1, 64}), three({3, 16});
  const ParameterSet parameters = cubeShadowMap().parse({"size=256"});
  const Frame a = cubeShadowMap().render(one, request, parameters);
  const Frame b = cubeShadowMap().render(three, request, parameters);
  EXPECT_EQ(a.visibility, b.visibility);
  EXPECT_EQ(a.shadowCaster, b.shadowCaster);
  EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4)));
}

TEST(CubeShadowMap, RefusesAnImpossibleSize) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  RenderContext context({1, 64});
  for (const char* size : {"size=0", "size=8", "size=8192", "size=100.5"}) {
    EXPECT_THROW(cubeShadowMap().render(context, test::smallRequest(scene, 16, 16), cubeShadowMap().parse({size})),
                 InputError)
        << size;
  }
}

}  // namespace
}  // namespace sl
