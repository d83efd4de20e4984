// The Embree ground truth against closed forms: the exact shadow of a square,
// crossing counts through nested boxes and open quads, area-light fractions
// far from and inside a penumbra; then properties: the same bytes for any
// thread count, and primary rays that see what the rasterizer saw.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "pipeline/default_scene.h"
#include "pipeline/errors.h"
#include "pipeline/render_context.h"
#include "pipeline/scene_defaults.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/technique.h"
#include "truth_test_util.h"

namespace sl {
namespace {

using test::TruthTolerances;

Frame renderUnshadowed(const Scene& scene, const Camera& camera, const std::vector<Light>& lights, int width,
                       int height) {
  FrameRequest request;
  request.scene = &scene;
  request.camera = camera;
  request.lights = lights;
  request.width = width;
  request.height = height;
  RenderContext context({2, 32});
  const Technique* unshadowed = findTechnique("unshadowed");
  return unshadowed->render(context, request, unshadowed->parse());
}

// ---- A square occluder over a plane ------------------------------------------
//
// Floor y = 0 over [-6, 6]^2; occluder: the square [-1, 1]^2 at y = 2, facing
// up. A floor point P is in the exact hard shadow iff the segment from P to
// the light meets the open square: its point q at y = 2 has |q.x|, |q.z| < 1.

constexpr float kOccluderY = 2.0f, kOccluderHalf = 1.0f;

Scene squareOverPlane() {
  Scene scene;
  scene.materials.resize(1);
  scene.meshes.push_back(test::horizontalQuad("floor", 0.0f, -6.0f, 6.0f, -6.0f, 6.0f));
  scene.meshes.push_back(
      test::horizontalQuad("occluder", kOccluderY, -kOccluderHalf, kOccluderHalf, -kOccluderHalf, kOccluderHalf));
  for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
  scene.updateBounds();
  return scene;
}

Camera topDownCamera() {
  Camera camera;
  camera.eye = {0.3f, 14.0f, 0.2f};
  camera.target = {-0.5f, 0.0f, -0.3f};
  camera.up = {0.0f, 0.0f, -1.0f};
  camera.fovYDegrees = 50.0f;
  camera.nearPlane = 0.5f;
  camera.farPlane = 100.0f;
  return camera;
}

// The point where the ray from the floor point towards the light crosses
// the occluder's plane (double precision).
glm::dvec3 occluderPlaneCrossing(const glm::dvec3& pWorld, const Light& light) {
  const glm::dvec3 towards = light.type == Light::Type::Directional ? -glm::dvec3(light.direction)
                                                                     : glm::dvec3(light.position) - pWorld;
  return pWorld + towards * ((double(kOccluderY) - pWorld.y) / towards.y);
}

void expectExactSquareShadow(const Light& light) {
  const Scene scene = squareOverPlane();
  const Camera camera = topDownCamera();
  const std::vector<Light> lights = {light};
  const Frame frame = renderUnshadowed(scene, camera, lights, 160, 120);
  const truth::GroundTruth groundTruth(scene);
  const truth::TruthFrame truth = groundTruth.compute(frame, camera, lights, {});

  int shadowed = 0, lit = 0, skipped = 0;
  for (size_t p = 0; p < frame.meshId.size(); ++p) {
    if (frame.meshId[p] == 1) {
      EXPECT_EQ(truth.visibility[p], 1.0f) << "the occluder's top sees the light";
      continue;
    }
    if (frame.meshId[p] != 0) continue;
    const glm::dvec3 pWorld(frame.position[p]);
    const glm::dvec3 q = occluderPlaneCrossing(pWorld, light);
    const double inside = double(kOccluderHalf) - std::max(std::abs(q.x), std::abs(q.z));
    if (std::abs(inside) < TruthTolerances::kAnalyticEdge) {
      ++skipped;
      continue;
    }
    const float expected = inside > 0.0 ? 0.0f : 1.0f;
    ASSERT_EQ(truth.visibility[p], expected) << "pixel " << p << " at " << pWorld.x << ", " << pWorld.z;
    if (inside > 0.0) {
      ++shadowed;
      EXPECT_EQ(truth.blockerMesh[p], 1);
      EXPECT_NEAR(truth.blockerDistance[p], glm::length(q - pWorld),
                  TruthTolerances::kBlockerDistanceRelative * glm::length(q - pWorld));
      EXPECT_EQ(truth.crossingsLightFacing[p], 1);
      EXPECT_EQ(truth.crossingsAwayFacing[p], 0);
    } else {
      ++lit;
      EXPECT_EQ(truth.blockerMesh[p], -1);
      EXPECT_EQ(truth.crossingsLightFacing[p] + truth.crossingsAwayFacing[p], 0);
    }
  }
  EXPECT_GT(shadowed, 100);
  EXPECT_GT(lit, 5000);
  EXPECT_LT(skipped, 20);
}

TEST(TruthAnalytic, SquareShadowUnderPointLightIsTheExactProjection) {
  expectExactSquareShadow(test::pointLight({1.7f, 6.0f, 0.9f}));
}

TEST(TruthAnalytic, SquareShadowUnderDirectionalLightIsTheExactProjection) {
  expectExactSquareShadow(test::directionalLight({-0.45f, -1.0f, 0.35f}));
}

// ---- Crossing counts ---------------------------------------------------------

// Floor points under k = 3, 2, 1, 0 nested closed boxes, lit from straight
// above (a sun, or a lamp high enough that no ray leaves through a side):
// each box is entered through its bottom (front faces the point,
// away from the light) and left through its top (front faces the light).
TEST(TruthCrossings, NestedClosedBoxesCountKEachWay) {
  Scene scene;
  scene.materials.resize(1);
  scene.meshes.push_back(test::horizontalQuad("floor", 0.0f, -6.0f, 6.0f, -6.0f, 6.0f));
  for (const float half : {0.5f, 1.0f, 1.5f}) scene.meshes.push_back(test::closedBox("box", {0, 3, 0}, glm::vec3(half)));
  for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
  scene.updateBounds();
  const truth::GroundTruth groundTruth(scene);

  const float xs[] = {0.01f, 0.75f, 1.25f, 2.2f};
  const int expected[] = {3, 2, 1, 0};
  std::vector<test::SurfacePoint> points;
  for (const float x : xs) {
    const float z = 0.13f;
    points.push_back({{x, 0.0f, z}, {0, 1, 0}, 0, test::quadTriangle(x, z, -6, 6, -6, 6)});
  }
  for (const Light& light : {test::directionalLight({0, -1, 0}), test::pointLight({0.02f, 100.0f, 0.1f})}) {
    const std::vector<Light> lights = {light};
    const truth::TruthFrame truth =
        groundTruth.compute(test::frameOfPoints(points, 1), topDownCamera(), lights, {});
    for (size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(truth.crossingsLightFacing[i], expected[i]) << "point " << i;
      EXPECT_EQ(truth.crossingsAwayFacing[i], expected[i]) << "point " << i;
      EXPECT_EQ(truth.visibility[i], expected[i] == 0 ? 1.0f : 0.0f);
      if (expected[i] > 0) {
        EXPECT_EQ(truth.blockerMesh[i], 3) << "the outermost box is the first occluder";
      }
    }
  }
}

// An open quad is crossed once: light-facing when its front is up towards
// the light, away-facing when it faces down.
TEST(TruthCrossings, AnOpenQuadCountsOnce) {
  for (const bool facingUp : {true, false}) {
    Scene scene;
    scene.materials.resize(1);
    scene.meshes.push_back(test::horizontalQuad("floor", 0.0f, -6.0f, 6.0f, -6.0f, 6.0f));
    scene.meshes.push_back(test::horizontalQuad("sheet", 4.0f, -1.0f, 1.0f, -1.0f, 1.0f, facingUp));
    for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
    scene.updateBounds();
    const truth::GroundTruth groundTruth(scene);
    const std::vector<Light> lights = {test::pointLight({0.1f, 8.0f, -0.2f})};
    const truth::TruthFrame truth = groundTruth.compute(
        test::frameOfPoints({{{0.3f, 0.0f, 0.1f}, {0, 1, 0}, 0, test::quadTriangle(0.3f, 0.1f, -6, 6, -6, 6)}}, 1),
        topDownCamera(), lights, {});
    EXPECT_EQ(truth.crossingsLightFacing[0], facingUp ? 1 : 0);
    EXPECT_EQ(truth.crossingsAwayFacing[0], facingUp ? 0 : 1);
    EXPECT_EQ(truth.visibility[0], 0.0f);
  }
}

// ---- Area lights -------------------------------------------------------------

// Deep in the umbra every sample is blocked, far outside none is, and at the
// hard shadow's edge some are: exactly 0, exactly 1, strictly between.
TEST(TruthAreaLights, FractionIsZeroInsideOneOutsideAndBetweenInThePenumbra) {
  const Scene scene = squareOverPlane();
  const truth::GroundTruth groundTruth(scene);
  struct Case {
    Light light;
    float radius, hardEdgeX;
  };
  // Point light at height 6 over the centre: the hard edge at x = 1 * 6 / 4.
  // Vertical directional light: the hard edge right below the square's.
  const Case cases[] = {{test::pointLight({0.0f, 6.0f, 0.0f}), 0.3f, 1.5f},
                        {test::directionalLight({0.0f, -1.0f, 0.0f}), 0.05f, 1.0f}};
  for (const Case& c : cases) {
    const float z = 0.07f;
    std::vector<test::SurfacePoint> points;
    for (const float x : {0.02f, c.hardEdgeX, 5.0f}) {
      points.push_back({{x, 0.0f, z}, {0, 1, 0}, 0, test::quadTriangle(x, z, -6, 6, -6, 6)});
    }
    truth::TruthOptions options;
    options.lightRadius = c.radius;
    options.areaSamples = 64;
    const std::vector<Light> lights = {c.light};
    const truth::TruthFrame truth = groundTruth.compute(test::frameOfPoints(points, 1), topDownCamera(), lights, options);
    EXPECT_EQ(truth.visibility[0], 0.0f) << "umbra";
    EXPECT_GT(truth.visibility[1], 0.2f) << "penumbra";
    EXPECT_LT(truth.visibility[1], 0.8f) << "penumbra";
    EXPECT_EQ(truth.visibility[2], 1.0f) << "outside";
  }
}

// ---- Properties on the default scene ------------------------------------------

struct DefaultView {
  Scene scene;
  Camera camera;
  Frame frame;
};

const DefaultView& defaultView() {
  static const DefaultView view = [] {
    DefaultView v;
    v.scene = makeDefaultScene();
    addDefaultViewAndLights(v.scene);
    v.camera = v.scene.cameras.front();
    v.frame = renderUnshadowed(v.scene, v.camera, v.scene.lights, 120, 80);
    return v;
  }();
  return view;
}

TEST(TruthDeterminism, SameBytesForOneTwoAndThreeThreads) {
  const DefaultView& view = defaultView();
  const truth::GroundTruth groundTruth(view.scene);
  truth::TruthOptions options;
  options.lightRadius = 0.2f;
  options.areaSamples = 9;
  options.reflections = true;
  options.aoSamples = 4;
  std::optional<truth::TruthFrame> first;
  for (const int threads : {1, 2, 3}) {
    options.threads = threads;
    const truth::TruthFrame truth = groundTruth.compute(view.frame, view.camera, view.scene.lights, options);
    if (!first) {
      first = truth;
      continue;
    }
    EXPECT_EQ(truth.visibility, first->visibility) << threads << " threads";
    EXPECT_EQ(truth.blockerMesh, first->blockerMesh);
    EXPECT_EQ(truth.blockerPrimitive, first->blockerPrimitive);
    EXPECT_EQ(truth.blockerDistance, first->blockerDistance);
    EXPECT_EQ(truth.crossingsLightFacing, first->crossingsLightFacing);
    EXPECT_EQ(truth.crossingsAwayFacing, first->crossingsAwayFacing);
    EXPECT_EQ(truth.primaryMismatch, first->primaryMismatch);
    EXPECT_EQ(truth.ambientAccess, first->ambientAccess);
    EXPECT_EQ(truth.raysCast, first->raysCast);
    ASSERT_EQ(truth.reflectionHit.size(), first->reflectionHit.size());
    for (size_t p = 0; p < truth.reflectionHit.size(); ++p) ASSERT_EQ(truth.reflectionHit[p], first->reflectionHit[p]);
  }
}

TEST(TruthPrimary, EmbreeSeesWhatTheRasterizerSawOnTheDefaultScene) {
  const DefaultView& view = defaultView();
  const truth::GroundTruth groundTruth(view.scene);
  const truth::TruthFrame truth = groundTruth.compute(view.frame, view.camera, view.scene.lights, {});
  size_t covered = 0, mismatched = 0;
  for (size_t p = 0; p < truth.primaryMismatch.size(); ++p) {
    covered += view.frame.meshId[p] >= 0;
    mismatched += truth.primaryMismatch[p];
  }
  EXPECT_GT(covered, 3000u);
  EXPECT_LE(double(mismatched), TruthTolerances::kPrimaryMismatchFraction * double(covered))
      << mismatched << " of " << covered << " covered pixels disagree";
  std::cout << "[ note ] primary mismatches: " << mismatched << " of " << covered << " covered pixels\n";
}

// A mesh id the truth scene does not hold (a technique's own floor) is a
// mismatch, and so is a background pixel where Embree hits something.
TEST(TruthPrimary, IdsOutsideTheSceneAndFalseBackgroundAreMismatches) {
  const DefaultView& view = defaultView();
  const truth::GroundTruth groundTruth(view.scene);
  Frame frame = view.frame;
  const size_t centre = size_t(frame.height / 2) * size_t(frame.width) + size_t(frame.width / 2);
  ASSERT_GE(frame.meshId[centre], 0);
  const size_t other = centre + 3;
  ASSERT_GE(frame.meshId[other], 0);
  frame.meshId[centre] = int32_t(view.scene.meshes.size());
  frame.meshId[other] = -1;
  frame.position[other].w = 0.0f;
  const truth::TruthFrame truth = groundTruth.compute(frame, view.camera, view.scene.lights, {});
  EXPECT_EQ(truth.primaryMismatch[centre], 1);
  EXPECT_EQ(truth.primaryMismatch[other], 1);
  EXPECT_EQ(truth.visibility[other * size_t(truth.lightCount)], 1.0f) << "background counts as lit";
}

// Hard visibility of the first light and its crossings agree everywhere:
// shadowed exactly where the segment crosses something.
TEST(TruthCrossings, FirstLightVisibilityMatchesItsCrossings) {
  const DefaultView& view = defaultView();
  const truth::GroundTruth groundTruth(view.scene);
  const truth::TruthFrame truth = groundTruth.compute(view.frame, view.camera, view.scene.lights, {});
  size_t shadowed = 0;
  for (size_t p = 0; p < truth.primaryMismatch.size(); ++p) {
    const int total = truth.crossingsLightFacing[p] + truth.crossingsAwayFacing[p];
    ASSERT_EQ(truth.visibility[p * size_t(truth.lightCount)], total == 0 ? 1.0f : 0.0f) << "pixel " << p;
    shadowed += total > 0;
  }
  EXPECT_GT(shadowed, 100u);
}

// crossingsLight chooses the light: the sun's crossings agree with the
// sun's visibility, and differ from the lamp's somewhere.
TEST(TruthCrossings, CountedForTheChosenLight) {
  const DefaultView& view = defaultView();
  ASSERT_EQ(view.scene.lights.size(), 2u);
  const truth::GroundTruth groundTruth(view.scene);
  truth::TruthOptions options;
  options.crossingsLight = 1;
  const truth::TruthFrame sun = groundTruth.compute(view.frame, view.camera, view.scene.lights, options);
  const truth::TruthFrame lamp = groundTruth.compute(view.frame, view.camera, view.scene.lights, {});
  EXPECT_EQ(sun.crossingsLight, 1);
  EXPECT_EQ(lamp.crossingsLight, 0);
  size_t differ = 0;
  for (size_t p = 0; p < sun.primaryMismatch.size(); ++p) {
    const int total = sun.crossingsLightFacing[p] + sun.crossingsAwayFacing[p];
    ASSERT_EQ(sun.visibility[p * 2 + 1], total == 0 ? 1.0f : 0.0f) << "pixel " << p;
    differ += sun.crossingsLightFacing[p] != lamp.crossingsLightFacing[p];
  }
  EXPECT_GT(differ, 100u);
  options.crossingsLight = 2;  // no such light: no crossings
  EXPECT_EQ(groundTruth.compute(view.frame, view.camera, view.scene.lights, options).crossingsLight, -1);
}

TEST(TruthInput, RejectsFramesWithoutPlanesAndBadOptions) {
  const DefaultView& view = defaultView();
  const truth::GroundTruth groundTruth(view.scene);
  Frame empty;
  EXPECT_THROW(groundTruth.compute(empty, view.camera, view.scene.lights, {}), InputError);
  truth::TruthOptions options;
  options.lightRadius = -1.0f;
  EXPECT_THROW(groundTruth.compute(view.frame, view.camera, view.scene.lights, options), InputError);
  options = {};
  options.areaSamples = 0;
  EXPECT_THROW(groundTruth.compute(view.frame, view.camera, view.scene.lights, options), InputError);
}

}  // namespace
}  // namespace sl

namespace sl {
namespace {

// A mirror ray from a floor point under a floating box hits the box's bottom
// face where the reflected view ray, computed in double, meets y = 2.5.
TEST(TruthReflections, MirrorRayHitsWhereTheReflectedViewRayMeetsTheOccluder) {
  Scene scene;
  scene.materials.resize(1);
  scene.meshes.push_back(test::horizontalQuad("floor", 0.0f, -6.0f, 6.0f, -6.0f, 6.0f));
  scene.meshes.push_back(test::closedBox("box", {0, 3, 0}, glm::vec3(0.5f)));
  for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
  scene.updateBounds();
  const truth::GroundTruth groundTruth(scene);
  const Camera camera = topDownCamera();
  const glm::vec3 p(0.05f, 0.0f, 0.07f), q(5.0f, 0.0f, 5.5f);  // under the box; far from it
  const std::vector<test::SurfacePoint> points = {{p, {0, 1, 0}, 0, test::quadTriangle(p.x, p.z, -6, 6, -6, 6)},
                                                  {q, {0, 1, 0}, 0, test::quadTriangle(q.x, q.z, -6, 6, -6, 6)}};
  truth::TruthOptions options;
  options.reflections = true;
  options.crossings = false;
  const std::vector<Light> lights = {test::directionalLight({0, -1, 0})};
  const truth::TruthFrame truth = groundTruth.compute(test::frameOfPoints(points, 1), camera, lights, options);
  ASSERT_EQ(truth.reflectionHit.size(), 2u);
  // Expected: reflect the view direction about +Y and walk to y = 2.5.
  const glm::dvec3 view = glm::normalize(glm::dvec3(p) - glm::dvec3(camera.eye));
  const glm::dvec3 mirror(view.x, -view.y, view.z);
  const glm::dvec3 expected = glm::dvec3(p) + mirror * ((2.5 - double(p.y)) / mirror.y);
  EXPECT_EQ(truth.reflectionHit[0].w, 1.0f) << "the box";
  EXPECT_NEAR(truth.reflectionHit[0].x, expected.x, 1e-4);
  EXPECT_NEAR(truth.reflectionHit[0].y, 2.5, 1e-4);
  EXPECT_NEAR(truth.reflectionHit[0].z, expected.z, 1e-4);
  EXPECT_EQ(truth.reflectionHit[1].w, -1.0f) << "the far point's mirror ray sees the sky";
}

// Ambient access: 1 on an open floor far from anything, 0 inside a closed
// box, and strictly between under a low roof.
TEST(TruthAmbient, AccessIsOneInTheOpenZeroInsideABoxBetweenUnderARoof) {
  Scene scene;
  scene.materials.resize(1);
  scene.meshes.push_back(test::horizontalQuad("floor", 0.0f, -20.0f, 20.0f, -20.0f, 20.0f));
  scene.meshes.push_back(test::closedBox("box", {10, 1, 10}, glm::vec3(1.0f)));
  scene.meshes.push_back(test::horizontalQuad("roof", 0.5f, -13.0f, -7.0f, -13.0f, -7.0f, false));
  for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
  scene.updateBounds();
  const truth::GroundTruth groundTruth(scene);
  const glm::vec3 open(-1.0f, 0.0f, 1.5f), inside(10.0f, 0.5f, 10.0f), underRoof(-12.5f, 0.0f, -10.0f);
  const std::vector<test::SurfacePoint> points = {
      {open, {0, 1, 0}, 0, test::quadTriangle(open.x, open.z, -20, 20, -20, 20)},
      // A point inside the box with a made-up surface id of the floor.
      {inside, {0, 1, 0}, 0, test::quadTriangle(inside.x, inside.z, -20, 20, -20, 20)},
      {underRoof, {0, 1, 0}, 0, test::quadTriangle(underRoof.x, underRoof.z, -20, 20, -20, 20)}};
  truth::TruthOptions options;
  options.aoSamples = 64;
  options.aoDistance = 3.0f;
  options.crossings = false;
  const truth::TruthFrame truth =
      groundTruth.compute(test::frameOfPoints(points, 1), topDownCamera(), std::vector<Light>{}, options);
  ASSERT_EQ(truth.ambientAccess.size(), 3u);
  EXPECT_EQ(truth.ambientAccess[0], 1.0f);
  EXPECT_EQ(truth.ambientAccess[1], 0.0f);
  EXPECT_GT(truth.ambientAccess[2], 0.0f);
  EXPECT_LT(truth.ambientAccess[2], 0.5f) << "a roof half a unit up, 0.5 from its edge, hides most of the sky";
}

}  // namespace
}  // namespace sl
