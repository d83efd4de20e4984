// raytraced-shadow against the diff's classification: zero false pixels for
// every light on the default scene and on every shared scene (the technique
// casts the truth's own rays, so this checks that the classification agrees
// with itself, scene by scene), its casters, determinism.
#include <filesystem>

#include <gtest/gtest.h>

#include "pipeline/gltf_loader.h"
#include "pipeline/report/classify.h"
#include "pipeline/scene_defaults.h"
#include "pipeline/truth/ground_truth.h"
#include "technique_test_util.h"
#include "tests/shared_scene_files.h"

namespace sl {
namespace {

// Renders raytraced-shadow as `shadowlab diff` does (casters recorded) and
// judges every light against the hard-shadow truth.
void expectNoFalsePixel(const Scene& scene, int width, int height) {
  const Technique* technique = findTechnique("raytraced-shadow");
  ASSERT_NE(technique, nullptr);
  FrameRequest request = test::smallRequest(scene, width, height);
  request.recordShadowCasters = true;
  RenderContext context({2, 32});
  const Frame frame = technique->render(context, request, technique->parse());
  const truth::GroundTruth groundTruth(scene);
  const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
  int64_t judged = 0;
  for (int l = 0; l < int(request.lights.size()); ++l) {
    report::ClassifyOptions options;
    options.light = l;
    options.contactDistance = report::contactDistanceFor(scene);
    const report::ClassCounts counts = report::classify(frame, truth, request.lights, options).counts;
    EXPECT_EQ(counts.falseTotal(), 0) << "light " << l << ": " << counts.falseShadowAcne << " acne, "
                                      << counts.falseShadowOther << " other false shadow, "
                                      << counts.falseLightContact << " contact, " << counts.falseLightOther
                                      << " other false light";
    judged += counts.counted;
  }
  EXPECT_GT(judged, 0) << "no pixel judged: the check would be empty";
}

TEST(RaytracedShadow, NoFalsePixelOnTheDefaultScene) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  expectNoFalsePixel(scene, 160, 100);
}

// The default scene's lights throw shadows the camera sees, and each
// shadowed pixel names the mesh in the way.
TEST(RaytracedShadow, ShadowsAndTheirCasters) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("raytraced-shadow");
  FrameRequest request = test::smallRequest(scene, 120, 80);
  request.recordShadowCasters = true;
  RenderContext context({2, 32});
  const Frame frame = technique->render(context, request, technique->parse());
  ASSERT_EQ(frame.shadowCaster.size(), frame.visibility.size());
  size_t shadowed = 0;
  for (size_t slot = 0; slot < frame.visibility.size(); ++slot) {
    const bool lit = frame.visibility[slot] == 1.0f;
    EXPECT_TRUE(lit || frame.visibility[slot] == 0.0f) << "hard shadows only";
    EXPECT_EQ(lit, frame.shadowCaster[slot] < 0) << slot;
    if (!lit) {
      EXPECT_LT(size_t(frame.shadowCaster[slot]), scene.meshes.size());
    }
    shadowed += !lit;
  }
  EXPECT_GT(shadowed, frame.visibility.size() / 50);
}

TEST(RaytracedShadow, IdenticalForEveryThreadCount) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  test::expectSameForAnyThreadCount(scene, "raytraced-shadow");
}

// ---- Every shared scene ------------------------------------------------------

const std::filesystem::path kScenes = std::filesystem::path(SHADOWLAB_SHARED_DIR) / "scenes";

class RaytracedShadowScenes : public testing::TestWithParam<std::filesystem::path> {};

TEST_P(RaytracedShadowScenes, NoFalsePixelForAnyLight) {
  Scene scene = loadGltf(GetParam());
  addDefaultViewAndLights(scene);
  expectNoFalsePixel(scene, 64, 48);
}

INSTANTIATE_TEST_SUITE_P(Shared, RaytracedShadowScenes, testing::ValuesIn(test::sharedSceneFiles(kScenes)),
                         test::sceneTestName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RaytracedShadowScenes);

}  // namespace
}  // namespace sl
