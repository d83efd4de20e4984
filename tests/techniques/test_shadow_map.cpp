// shadow-map against the Embree truth on the default scene: the classic
// curves (acne falls and peter-panning rises with bias), the light frustum
// holding the scene, determinism.

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/light_depth_map.h"
#include "technique_test_util.h"

namespace sl {
namespace {

// Renders shadow-map with only a constant bias and judges the light `l`.
report::ClassCounts judge(const Scene& scene, float constantBias, int light) {
  const Technique* technique = findTechnique("shadow-map");
  const FrameRequest request = test::smallRequest(scene, 160, 100);
  RenderContext context({2, 32});
  const Frame frame = technique->render(
      context, request,
      technique->parse({"constant_bias=" + std::to_string(constantBias), "slope_bias=0", "offset_units=0"}));
  const truth::GroundTruth groundTruth(scene);
  const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.light = light;
  options.contactDistance = report::contactDistanceFor(scene);
  return report::classify(frame, truth, request.lights, options).counts;
}

int directionalLight(const Scene& scene) {
  for (size_t l = 0; l < scene.lights.size(); ++l)
    if (scene.lights[l].type == Light::Type::Directional) return int(l);
  return -1;
}

TEST(ShadowMap, AcneFallsAndPeterPanningRisesWithBias) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const int sun = directionalLight(scene);
  ASSERT_GE(sun, 0);
  const report::ClassCounts none = judge(scene, 0.0f, sun), some = judge(scene, 0.02f, sun),
                            much = judge(scene, 0.5f, sun);
  // No bias: self-shadowing over a large part of the lit surfaces.
  EXPECT_GT(none.falseShadowAcne, none.counted / 5);
  // A small bias: almost every pixel right.
  EXPECT_LT(some.falsePercent(), 2.0);
  EXPECT_LT(some.falseShadowAcne, none.falseShadowAcne / 20);
  // A large bias: no acne, but shadows lift off at contact.
  EXPECT_LE(much.falseShadowAcne, some.falseShadowAcne);
  EXPECT_GT(much.falseLightContact, some.falseLightContact);
}

// The sun's orthographic box, and a point light's frustum when the light is
// outside the scene's bounding sphere, hold every corner of the bounds. (A
// point light inside the sphere cannot see all of it with one map: that is
// cube-shadow-map's job; points outside the map count as lit.)
TEST(ShadowMap, LightFrustumHoldsTheWholeScene) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
  const float radius = 0.5f * glm::length(scene.boundsMax - scene.boundsMin);
  Light sun = scene.lights[size_t(directionalLight(scene))];
  Light distantLamp;
  distantLamp.type = Light::Type::Point;
  distantLamp.position = centre + glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)) * (3.0f * radius);
  for (const Light& light : {sun, distantLamp}) {
    const LightView view = fitLightView(scene, light, 1024);
    EXPECT_GT(view.texelWorldSize, 0.0f);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 p((corner & 1) ? scene.boundsMax.x : scene.boundsMin.x,
                        (corner & 2) ? scene.boundsMax.y : scene.boundsMin.y,
                        (corner & 4) ? scene.boundsMax.z : scene.boundsMin.z);
      const glm::vec4 clip = view.clipFromWorld * glm::vec4(p, 1.0f);
      ASSERT_GT(clip.w, 0.0f);
      for (int axis = 0; axis < 3; ++axis) EXPECT_LE(std::abs(clip[axis] / clip.w), 1.0f + 1e-5f) << corner;
    }
  }
}

TEST(ShadowMap, IdenticalForEveryThreadCount) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  test::expectSameForAnyThreadCount(scene, "shadow-map", {"size=512"});
  test::expectSameForAnyThreadCount(scene, "shadow-map", {"size=512", "receiver_plane=1", "fit=camera"});
}

TEST(ShadowMap, RefusesAnImpossibleSize) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  const Technique* technique = findTechnique("shadow-map");
  RenderContext context({1, 64});
  for (const char* size : {"size=0", "size=8", "size=20000", "size=100.5"}) {
    EXPECT_THROW(technique->render(context, test::smallRequest(scene, 16, 16), technique->parse({size})), InputError)
        << size;
  }
}

}  // namespace
}  // namespace sl
