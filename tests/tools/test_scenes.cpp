// Every scene in ../shared/scenes, rendered with every foundation technique
// at a small size: the image covers the scene, holds no NaN, and the planar
// shadow darkens part of its receiver. Then z-fail shadow volumes on the
// zdm2 arena (open, non-manifold level geometry) against the truth, count
// for count.
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/gltf_loader.h"
#include "pipeline/report/classify.h"
#include "pipeline/report/reflection_error.h"
#include "pipeline/scene_defaults.h"
#include "pipeline/truth/ground_truth.h"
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

// z-fail with the general method (every crossing counted) on the arena,
// from above and from inside (the eye in two volumes of the sun), judged
// for the sun: no count error away from a count edge (where a volume face
// or a surface edge grazes the pixel, and the rasterizer's fill rule and
// Embree's ray test may decide differently), and lit/shadowed right on at
// least 99.9 % of the pixels.
TEST(ShadowVolumeScenes, Zdm2CountsMatchTheTruthAwayFromCountEdges) {
  const std::filesystem::path file = kScenes / "sauerbraten_zdm2" / "zdm2.glb";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is missing";
  Scene scene = loadGltf(file);
  addDefaultViewAndLights(scene);
  const truth::GroundTruth groundTruth(scene);
  const Technique* technique = findTechnique("shadow-volume");
  struct View {
    glm::vec3 eye, target;
    float nearPlane, farPlane;
  };
  for (const View& view : {View{{0, 700, 500}, {0, 0, 0}, 0.0f, 0.0f}, View{{-300, 150, 250}, {100, 0, -100}, 1, 2000}}) {
    FrameRequest request;
    request.scene = &scene;
    request.camera = scene.cameras.front();
    request.camera.eye = view.eye;
    request.camera.target = view.target;
    if (view.nearPlane > 0.0f) {
      request.camera.nearPlane = view.nearPlane;
      request.camera.farPlane = view.farPlane;
    }
    request.lights = scene.lights;
    request.width = 320;
    request.height = 180;
    RenderContext context({2, 32});
    for (const char* counting : {"zfail", "mixed"}) {
      const Frame frame = technique->render(context, request, technique->parse({std::string("counting=") + counting}));
      const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
      report::ClassifyOptions options;
      options.expectedStencil = report::expectedTriangleVolumes;
      const report::Classification c = report::classify(frame, truth, request.lights, options);
      const std::string what = std::string(counting) + " from " + std::to_string(view.eye.x) + "," +
                               std::to_string(view.eye.y) + "," + std::to_string(view.eye.z);
      EXPECT_GT(c.counts.counted, 20000) << what;
      EXPECT_EQ(c.stencilCountErrors - c.stencilCountErrorsAtEdges, 0) << what;
      EXPECT_LE(double(c.counts.falseTotal()), 0.001 * double(c.counts.counted)) << what;
    }
  }
}

// The zdm2 arena with a mirror floor at height 20 (its lower parts
// flooded), both planar-reflection methods, shadows from Embree's rays:
// against the truth's mirror rays only the fill rule and interpolation are
// left (at 640 x 360, 4 of 34,624 mirror pixels are off by more than 0.05).
TEST(ReflectionScenes, Zdm2MirrorFloorMatchesTheTruth) {
  const std::filesystem::path file = kScenes / "sauerbraten_zdm2" / "zdm2.glb";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is missing";
  Scene scene = loadGltf(file);
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("planar-reflection");
  technique->prepareScene(scene, technique->parse({"mirror_floor=20"}));
  const truth::GroundTruth groundTruth(scene);
  FrameRequest request;
  request.scene = &scene;
  request.camera = scene.cameras.front();
  request.camera.eye = {0, 700, 500};
  request.camera.target = {0, 0, 0};
  request.lights = scene.lights;
  request.width = 320;
  request.height = 180;
  RenderContext context({2, 32});
  for (const char* method : {"method=geometry", "method=camera"}) {
    const Frame frame = technique->render(context, request, technique->parse({method, "shadows=raytraced-shadow"}));
    truth::TruthOptions options;
    truth::traceReflectionsOf(frame, options);
    const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, options);
    const auto error = report::reflectionErrorOf(frame, truth);
    ASSERT_TRUE(error.has_value()) << method;
    EXPECT_GT(error->mirrorPixels, 5000) << method;
    EXPECT_LT(error->rms, 0.01) << method;
    EXPECT_LE(error->overPercent(), 0.2) << method;
  }
}

}  // namespace
}  // namespace sl
