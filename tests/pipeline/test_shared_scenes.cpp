// Every scene in ../shared/scenes loads, with the triangle counts their
// SOURCE.md files state ("triangles as drawn by the default scene").
#include "gltf_fixture.h"
#include "mesh_checks.h"
#include "pipeline/errors.h"
#include "pipeline/gltf_loader.h"
#include "pipeline/scene_defaults.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace sl {
namespace {

namespace fs = std::filesystem;

struct SharedScene {
  const char* file;  // relative to scenes/
  size_t triangles;  // from the folder's SOURCE.md
  bool flatNormals;  // the file has no NORMAL attributes (the OBJ conversions, Fox)
};

void PrintTo(const SharedScene& scene, std::ostream* os) { *os << scene.file; }

// Per file; sponza2022_ivy_curtains' README row (70,985) is the sum of its two files.
const SharedScene kScenes[] = {
    {"sauerbraten_pandora/pandora.glb", 60'810, true},
    {"sauerbraten_zdm2/zdm2.glb", 70'754, true},
    {"sponza2022_ivy_curtains/sponza_curtains.gltf", 55'115, false},
    {"sponza2022_ivy_curtains/sponza_ivy.gltf", 15'870, false},
    {"box/Box.glb", 12, false},
    {"fox/Fox.glb", 576, true},
    {"barramundi_fish/BarramundiFish.gltf", 3'864, false},
    {"metal_rough_spheres/MetalRoughSpheresNoTextures.glb", 1'040'409, false},
    {"suzanne/Suzanne.gltf", 3'936, false},
    {"avocado/Avocado.gltf", 682, false},
    {"boombox/BoomBox.gltf", 6'036, false},
    {"two_sided_plane/TwoSidedPlane.gltf", 2, false},
    {"sheen_cloth/SheenCloth.gltf", 115'200, false},
    {"alpha_blend_mode_test/AlphaBlendModeTest.glb", 61, false},
    {"glass_broken_window/GlassBrokenWindow.glb", 987, false},
    {"flight_helmet/FlightHelmet.gltf", 94'722, false},
};

fs::path scenesDir() {
  const fs::path shared = test::sharedDir();
  return shared.empty() ? fs::path() : shared / "scenes";
}

class SharedScenes : public testing::TestWithParam<SharedScene> {};

TEST_P(SharedScenes, LoadsWithStatedTriangleCount) {
  if (scenesDir().empty() || !fs::exists(scenesDir())) GTEST_SKIP() << "no shared scenes folder";
  const SharedScene& expected = GetParam();
  Scene scene = loadGltf(scenesDir() / expected.file);

  EXPECT_EQ(scene.triangleCount(), expected.triangles);
  for (const MeshInstance& mesh : scene.meshes) {
    EXPECT_EQ(mesh.hasFlatNormals, expected.flatNormals) << mesh.name;
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << mesh.name;
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    for (uint32_t index : mesh.indices) ASSERT_LT(index, mesh.positions.size()) << mesh.name;
    for (const glm::vec3& p : mesh.positions)
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << mesh.name;
    if (!mesh.texcoords.empty()) {
      EXPECT_EQ(mesh.texcoords.size(), mesh.positions.size());
    }
    if (mesh.materialIndex >= 0) {
      EXPECT_LT(size_t(mesh.materialIndex), scene.materials.size());
    }
  }
  for (const Material& material : scene.materials) {
    if (material.baseColorTexture >= 0) {
      EXPECT_LT(size_t(material.baseColorTexture), scene.textures.size());
    }
  }
  EXPECT_TRUE(glm::all(glm::lessThanEqual(scene.boundsMin, scene.boundsMax)));

  // None of these files has a camera or a light: the defaults fill in, logged.
  EXPECT_TRUE(scene.cameras.empty());
  EXPECT_TRUE(scene.lights.empty());
  addDefaultViewAndLights(scene);
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_EQ(scene.cameras[0].source, "default");
  EXPECT_EQ(scene.lights.size(), 2u);
  const auto logged = [&](const char* text) {
    return std::any_of(scene.log.begin(), scene.log.end(),
                       [&](const std::string& s) { return s.find(text) != std::string::npos; });
  };
  EXPECT_TRUE(logged("no camera in scene: framed the bounds with a default camera"));
  EXPECT_TRUE(logged("no light in scene"));
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SharedScenes, testing::ValuesIn(kScenes), [](const auto& info) {
  std::string name = fs::path(info.param.file).stem().string();
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
});

// A scene added to the folder must be added to the table above.
TEST(SharedScenesTable, CoversEveryFileInTheFolder) {
  if (scenesDir().empty() || !fs::exists(scenesDir())) GTEST_SKIP() << "no shared scenes folder";
  std::set<std::string> listed;
  for (const SharedScene& s : kScenes) listed.insert(s.file);
  for (const auto& entry : fs::recursive_directory_iterator(scenesDir())) {
    const std::string extension = entry.path().extension().string();
    if (extension == ".gltf" || extension == ".glb") {
      EXPECT_TRUE(listed.count(fs::relative(entry.path(), scenesDir()).string())) << entry.path();
    }
  }
}

TEST(SharedScenesTable, ZdmHasFlatNormalsAndBoxIsClosedAndCounterClockwise) {
  if (scenesDir().empty() || !fs::exists(scenesDir())) GTEST_SKIP() << "no shared scenes folder";
  const Scene zdm2 = loadGltf(scenesDir() / "sauerbraten_zdm2/zdm2.glb");
  for (const MeshInstance& mesh : zdm2.meshes) {
    ASSERT_TRUE(mesh.hasFlatNormals);
    for (size_t t = 0; t < mesh.indices.size(); t += 3)
      ASSERT_EQ(mesh.normals[mesh.indices[t]], mesh.normals[mesh.indices[t + 2]]);
  }
  const Scene box = loadGltf(scenesDir() / "box/Box.glb");
  ASSERT_EQ(box.meshes.size(), 1u);
  EXPECT_TRUE(test::weldedEdges(box.meshes[0], 1e-5f).closed());
  EXPECT_NEAR(test::signedVolume(box.meshes[0]), 1.0, 1e-5);  // the 1 m cube, CCW seen from outside
}

}  // namespace
}  // namespace sl
