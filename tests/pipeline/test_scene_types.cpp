// Scene types: texture sampling, camera matrices, scene queries, defaults.
#include "pipeline/scene.h"
#include "pipeline/scene_defaults.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sl {
namespace {

// Float tolerance for values computed by a handful of float operations.
constexpr float kEps = 1e-5f;

Texture twoByTwo() {
  // Row 0 is the top row: red, green; row 1: blue, white.
  Texture t;
  t.width = 2;
  t.height = 2;
  t.texelsLinear = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {1, 1, 1, 1}};
  return t;
}

TEST(TextureSample, TexelCentresReturnTexels) {
  const Texture t = twoByTwo();
  EXPECT_EQ(t.sample({0.25f, 0.25f}), glm::vec4(1, 0, 0, 1));  // top left = row 0 (glTF §3.8.3)
  EXPECT_EQ(t.sample({0.75f, 0.25f}), glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(t.sample({0.25f, 0.75f}), glm::vec4(0, 0, 1, 1));
}

TEST(TextureSample, BilinearBetweenCentres) {
  const glm::vec4 c = twoByTwo().sample({0.5f, 0.5f});  // equal weights of all four
  EXPECT_NEAR(c.r, 0.5f, kEps);
  EXPECT_NEAR(c.g, 0.5f, kEps);
  EXPECT_NEAR(c.b, 0.5f, kEps);
}

TEST(TextureSample, RepeatWrapsAndSurvivesHugeCoordinates) {
  const Texture t = twoByTwo();
  EXPECT_EQ(t.sample({1.25f, 2.25f}), t.sample({0.25f, 0.25f}));
  EXPECT_EQ(t.sample({-0.75f, -0.75f}), t.sample({0.25f, 0.25f}));
  // At u = 0 the filter straddles the seam: half of column 1, half of column 0.
  EXPECT_NEAR(t.sample({0.0f, 0.25f}).g, 0.5f, kEps);
  for (float u : {1e30f, -1e30f, INFINITY, NAN}) {
    const glm::vec4 c = t.sample({u, u});
    EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.a)) << u;
  }
  EXPECT_EQ(Texture{}.sample({0.3f, 0.3f}), glm::vec4(1.0f));  // no texture = white
}

TEST(CameraMatrices, FinitePerspectiveMapsNearAndFarToMinusOneAndOne) {
  Camera camera;
  camera.eye = {0, 0, 5};
  camera.target = {0, 0, 0};
  camera.nearPlane = 1.0f;
  camera.farPlane = 10.0f;
  const glm::mat4 clipFromWorld = camera.clipFromView(1.5f) * camera.viewFromWorld();
  const glm::vec4 nearClip = clipFromWorld * glm::vec4(0, 0, 4, 1);  // 1 in front of the eye
  const glm::vec4 farClip = clipFromWorld * glm::vec4(0, 0, -5, 1);  // 10 in front
  EXPECT_NEAR(nearClip.z / nearClip.w, -1.0f, kEps);
  EXPECT_NEAR(farClip.z / farClip.w, 1.0f, kEps);
}

TEST(CameraMatrices, InfiniteFarPlaneStaysBelowOne) {
  Camera camera;  // farPlane defaults to +inf
  camera.eye = {0, 0, 0};
  camera.target = {0, 0, -1};
  camera.nearPlane = 0.5f;
  ASSERT_TRUE(std::isinf(camera.farPlane));
  const glm::mat4 clipFromView = camera.clipFromView(1.0f);
  const glm::vec4 nearClip = clipFromView * glm::vec4(0, 0, -0.5f, 1);
  const glm::vec4 farClip = clipFromView * glm::vec4(0, 0, -1e6f, 1);
  EXPECT_NEAR(nearClip.z / nearClip.w, -1.0f, kEps);
  EXPECT_LT(farClip.z / farClip.w, 1.0f);
  EXPECT_GT(farClip.z / farClip.w, 0.99f);
  // The vertical field of view: a point at 45/2 degrees above the axis hits y = 1.
  camera.fovYDegrees = 45.0f;
  const float y = std::tan(glm::radians(22.5f));
  const glm::vec4 edge = camera.clipFromView(1.0f) * glm::vec4(0, y, -1, 1);
  EXPECT_NEAR(edge.y / edge.w, 1.0f, kEps);
}

TEST(SceneQueries, CountsFindsAndDefaultsMaterial) {
  Scene scene;
  MeshInstance a;
  a.name = "a";
  a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.normals.assign(3, {0, 0, 1});
  a.indices = {0, 1, 2};
  MeshInstance b = a;
  b.name = "b";
  b.indices = {0, 1, 2, 0, 2, 1};
  b.materialIndex = 0;
  scene.meshes = {a, b};
  scene.materials.push_back(Material{.name = "m", .doubleSided = true});
  EXPECT_EQ(scene.triangleCount(), 3u);
  ASSERT_NE(scene.findMesh("b"), nullptr);
  EXPECT_EQ(scene.findMesh("b")->triangleCount(), 2u);
  EXPECT_EQ(scene.findMesh("c"), nullptr);
  EXPECT_TRUE(scene.materialOf(b).doubleSided);
  EXPECT_EQ(scene.materialOf(a).baseColorFactor, glm::vec4(1.0f));  // glTF default material
  scene.updateBounds();
  EXPECT_EQ(scene.boundsMax, glm::vec3(1, 1, 0));
}

// Every corner of the bounds must project inside the default camera's view.
TEST(SceneDefaults, CameraFramesTheBoundsAndLightsAreAdded) {
  Scene scene;
  scene.boundsMin = {-3, 0, -1};
  scene.boundsMax = {5, 2, 4};
  addDefaultViewAndLights(scene);
  ASSERT_EQ(scene.cameras.size(), 1u);
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_EQ(scene.cameras[0].source, "default");
  EXPECT_EQ(scene.cameras[0].fovYDegrees, 45.0f);
  EXPECT_GT(scene.cameras[0].nearPlane, 0.0f);
  EXPECT_GT(scene.cameras[0].eye.y, scene.boundsMax.y);  // from above

  const glm::mat4 clipFromWorld = scene.cameras[0].clipFromView(1.0f) * scene.cameras[0].viewFromWorld();
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? scene.boundsMax.x : scene.boundsMin.x,
                      (corner & 2) ? scene.boundsMax.y : scene.boundsMin.y,
                      (corner & 4) ? scene.boundsMax.z : scene.boundsMin.z);
    const glm::vec4 clip = clipFromWorld * glm::vec4(p, 1.0f);
    EXPECT_GT(clip.w, 0.0f);
    for (int axis = 0; axis < 3; ++axis) EXPECT_LE(std::abs(clip[axis] / clip.w), 1.0f) << corner << " " << axis;
  }

  const Light& sun = scene.lights[0];
  EXPECT_EQ(sun.type, Light::Type::Directional);
  EXPECT_NEAR(glm::length(sun.direction), 1.0f, kEps);
  EXPECT_LT(sun.direction.y, 0.0f);
  EXPECT_EQ(scene.lights[1].type, Light::Type::Point);
  EXPECT_NEAR(scene.lights[1].position.y, 3.0f, kEps);  // 1.5 x the bounds height of 2
  auto logged = [&](const char* text) {
    return std::any_of(scene.log.begin(), scene.log.end(),
                       [&](const std::string& s) { return s.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(logged("no camera in scene: framed the bounds with a default camera"));
  EXPECT_TRUE(logged("no light in scene"));

  // A scene that has both keeps them.
  const size_t logSize = scene.log.size();
  addDefaultViewAndLights(scene);
  EXPECT_EQ(scene.cameras.size(), 1u);
  EXPECT_EQ(scene.lights.size(), 2u);
  EXPECT_EQ(scene.log.size(), logSize);
}

}  // namespace
}  // namespace sl
