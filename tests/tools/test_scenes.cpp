// Every scene in ../shared/scenes, rendered with every foundation technique
// at a small size: the image covers the scene, holds no NaN, and the planar
// shadow darkens part of its receiver.
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/gltf_loader.h"
#include "pipeline/scene_defaults.h"
#include "techniques/planar_shadow.h"
#include "techniques/technique.h"
#include "tests/shared_scene_files.h"

namespace sl {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(SHADOWLAB_SHARED_DIR) / "scenes";

class SceneRender : public testing::TestWithParam<std::filesystem::path> {};

TEST_P(SceneRender, BothTechniquesDrawTheScene) {
  Scene scene = loadGltf(GetParam());
  addDefaultViewAndLights(scene);
  FrameRequest request;
  request.scene = &scene;
  request.camera = scene.cameras.front();
  request.lights = scene.lights;
  request.width = 128;
  request.height = 96;
  RenderContext context({2, 32});
  for (const char* name : {"unshadowed", "planar-shadow"}) {
    const Technique* technique = findTechnique(name);
    technique->prepareScene(scene, technique->parse());
    const Frame frame = technique->render(context, request, technique->parse());
    size_t covered = 0, shadowed = 0;
    for (size_t p = 0; p < frame.color.size(); ++p) {
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(frame.color[p][c])) << name;
      covered += frame.position[p].w > 0.0f;
      for (int l = 0; l < frame.lightCount; ++l) shadowed += frame.visibility[p * frame.lightCount + l] == 0.0f;
    }
    // The default camera frames the scene's bounds: it fills a good part of the image.
    EXPECT_GT(covered, frame.color.size() / 50) << name;
    if (std::string(name) == "unshadowed") {
      EXPECT_EQ(shadowed, 0u);
    }
    // A scene that is one plane is its own receiver with nothing above it;
    // every other scene, seen by the default camera, shows some shadow.
    const bool onlyAPlane = scene.meshes.size() == 1 && planeOfMesh(scene.meshes[0]);
    if (std::string(name) == "planar-shadow" && scene.cameras.front().source == "default" && !onlyAPlane) {
      EXPECT_GT(shadowed, 0u) << "no planar shadow at all";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, SceneRender, testing::ValuesIn(test::sharedSceneFiles(kScenes)), test::sceneTestName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SceneRender);

}  // namespace
}  // namespace sl
