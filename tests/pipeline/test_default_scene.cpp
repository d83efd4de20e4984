// The built-in default scene: names, topology, orientation, normals.
#include "mesh_checks.h"
#include "pipeline/default_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sl {
namespace {

// Positions are exact multiples of 1/4 or sphere points; 1e-5 m welds the
// sphere's shared vertices and nothing else.
constexpr float kWeldQuantum = 1e-5f;
// Unit normals from float arithmetic.
constexpr float kUnitTolerance = 1e-5f;

TEST(DefaultScene, HasNamedMeshesCameraAndLights) {
  const Scene scene = makeDefaultScene();
  for (const char* name : {"ground", "box_tall", "box_cube", "box_float", "sphere", "open_box"})
    EXPECT_NE(scene.findMesh(name), nullptr) << name;
  for (const MeshInstance& mesh : scene.meshes) {
    EXPECT_FALSE(mesh.name.empty());
    EXPECT_GE(mesh.materialIndex, 0);
    EXPECT_LT(size_t(mesh.materialIndex), scene.materials.size());
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
  }
  EXPECT_EQ(scene.findMesh("ground")->triangleCount(), 2u);
  EXPECT_EQ(scene.findMesh("box_tall")->triangleCount(), 12u);
  EXPECT_EQ(scene.findMesh("sphere")->triangleCount(), 720u);  // 24 x 16 UV sphere
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_GT(scene.cameras[0].eye.y, scene.cameras[0].target.y);  // from above
  EXPECT_GT(scene.cameras[0].eye.z, scene.cameras[0].target.z);  // and in front (+Z)
  bool point = false, directional = false;
  for (const Light& light : scene.lights) {
    point |= light.type == Light::Type::Point;
    directional |= light.type == Light::Type::Directional;
  }
  EXPECT_TRUE(point && directional);
}

TEST(DefaultScene, DistinctMaterialColors) {
  const Scene scene = makeDefaultScene();
  for (size_t i = 0; i < scene.materials.size(); ++i)
    for (size_t j = i + 1; j < scene.materials.size(); ++j)
      EXPECT_NE(scene.materials[i].baseColorFactor, scene.materials[j].baseColorFactor) << i << " " << j;
}

TEST(DefaultScene, GroundFacesUpAtZero) {
  const Scene scene = makeDefaultScene();
  const MeshInstance& ground = *scene.findMesh("ground");
  for (const glm::vec3& p : ground.positions) EXPECT_EQ(p.y, 0.0f);
  for (const glm::vec3& n : ground.normals) EXPECT_EQ(n, glm::vec3(0, 1, 0));
  EXPECT_EQ(ground.boundsMax.x - ground.boundsMin.x, 20.0f);
  EXPECT_EQ(ground.boundsMax.z - ground.boundsMin.z, 20.0f);
}

TEST(DefaultScene, ClosedMeshesAreClosedAndCounterClockwise) {
  const Scene scene = makeDefaultScene();
  for (const char* name : {"box_tall", "box_cube", "box_float", "sphere"}) {
    const MeshInstance& mesh = *scene.findMesh(name);
    const test::EdgeReport edges = test::weldedEdges(mesh, kWeldQuantum);
    EXPECT_TRUE(edges.closed()) << name << ": boundary " << edges.boundary << ", non-manifold " << edges.nonManifold
                                << ", inconsistent " << edges.inconsistent;
    EXPECT_GT(test::signedVolume(mesh), 0.0) << name;  // CCW seen from outside
  }
  // The box volumes are known exactly.
  EXPECT_NEAR(test::signedVolume(*scene.findMesh("box_tall")), 1.5 * 3.0 * 1.5, 1e-5);
  EXPECT_NEAR(test::signedVolume(*scene.findMesh("box_cube")), 1.0, 1e-5);
}

TEST(DefaultScene, OpenMeshHasBoundaryEdges) {
  const Scene scene = makeDefaultScene();
  const MeshInstance& open = *scene.findMesh("open_box");
  const test::EdgeReport edges = test::weldedEdges(open, kWeldQuantum);
  EXPECT_EQ(edges.boundary, 4u);  // the rim of the missing top
  EXPECT_EQ(edges.nonManifold, 0u);
  EXPECT_EQ(edges.inconsistent, 0u);
  EXPECT_FALSE(edges.closed());
}

TEST(BuiltinScenes, ByName) {
  for (const std::string& name : builtinSceneNames()) {
    const std::optional<Scene> scene = makeBuiltinScene(name);
    ASSERT_TRUE(scene) << name;
    EXPECT_FALSE(scene->meshes.empty()) << name;
    EXPECT_EQ(scene->cameras.size(), 1u) << name;
    EXPECT_FALSE(scene->lights.empty()) << name;
  }
  EXPECT_FALSE(makeBuiltinScene("nope"));
  EXPECT_FALSE(makeBuiltinScene(""));
}

// What the open-meshes scene is for: an open quad, an edge of three
// triangles, an open box.
TEST(BuiltinScenes, OpenMeshesAreOpenAndNonManifold) {
  const Scene scene = makeOpenMeshScene();
  const test::EdgeReport quad = test::weldedEdges(*scene.findMesh("unlit_quad"), kWeldQuantum);
  EXPECT_EQ(quad.boundary, 4u);
  const test::EdgeReport fan = test::weldedEdges(*scene.findMesh("fan"), kWeldQuantum);
  EXPECT_EQ(fan.nonManifold, 1u);  // the shared edge
  EXPECT_EQ(fan.boundary, 6u);
  const test::EdgeReport box = test::weldedEdges(*scene.findMesh("open_box"), kWeldQuantum);
  EXPECT_EQ(box.boundary, 4u);
  EXPECT_FALSE(box.closed());
}

TEST(BuiltinScenes, NestedVolumesAreClosedBoxes) {
  const Scene scene = makeNestedVolumesScene();
  for (const MeshInstance& mesh : scene.meshes) {
    if (mesh.name == "ground") continue;
    EXPECT_TRUE(test::weldedEdges(mesh, kWeldQuantum).closed()) << mesh.name;
    EXPECT_GT(test::signedVolume(mesh), 0.0) << mesh.name;
  }
}

// Normals are unit length and point to the side from which the triangle is
// counter-clockwise (for flat faces the geometric normal equals the given one).
TEST(DefaultScene, NormalsAreUnitAndAgreeWithWinding) {
  for (const std::string& name : builtinSceneNames()) {
    const Scene scene = *makeBuiltinScene(name);
    for (const MeshInstance& mesh : scene.meshes) {
      for (const glm::vec3& n : mesh.normals) EXPECT_NEAR(glm::length(n), 1.0f, kUnitTolerance) << mesh.name;
      for (size_t t = 0; t < mesh.indices.size(); t += 3) {
        const glm::vec3 p0 = mesh.positions[mesh.indices[t]], p1 = mesh.positions[mesh.indices[t + 1]],
                        p2 = mesh.positions[mesh.indices[t + 2]];
        const glm::vec3 geometric = glm::cross(p1 - p0, p2 - p0);
        const glm::vec3 shading =
            mesh.normals[mesh.indices[t]] + mesh.normals[mesh.indices[t + 1]] + mesh.normals[mesh.indices[t + 2]];
        EXPECT_GT(glm::dot(geometric, shading), 0.0f) << name << " " << mesh.name << " triangle " << t / 3;
      }
    }
  }
}

}  // namespace
}  // namespace sl
