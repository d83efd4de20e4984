// shadow-map's biases and light-frustum fitting on the analytic
// square-occluder scene (square_occluder_scene.h): a well-chosen bias is
// wrong only beside the true shadow boundary; zero bias gives acne on the
// slanted receiver, a huge one peter-panning; receiver-plane bias removes
// most acne without any other bias; fitting the light to the camera shrinks
// the texels and is no worse. Plus the closed forms under them.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "square_occluder_scene.h"
#include "technique_test_util.h"
#include "techniques/light_depth_map.h"

namespace sl {
namespace {

constexpr int kWidth = 200, kHeight = 125;
// A false pixel this close (Chebyshev, pixels) to the true boundary is the
// boundary's aliasing, not a bias error (issue 5's "within 2 pixels").
constexpr int kBoundaryPixels = 2;
// With no bias a planar receiver shadows itself wherever the map's depth at
// the texel centre lies nearer the light than the point, about half of it:
// "acne is reported" means on at least this fraction of the ramp's pixels.
constexpr double kLargeAcneFraction = 0.2;

const test::SquareOccluderScene& fixture() {
  static const test::SquareOccluderScene scene;
  return scene;
}

struct Judged {
  Frame frame;
  truth::TruthFrame truth;
  report::Classification classification;
};

Judged judge(const std::vector<std::string>& sets) {
  const Scene& scene = fixture().scene;
  const Technique* technique = findTechnique("shadow-map");
  const FrameRequest request = test::smallRequest(scene, kWidth, kHeight);
  RenderContext context({2, 32});
  Judged judged;
  judged.frame = technique->render(context, request, technique->parse(sets));
  static const truth::GroundTruth groundTruth(scene);
  judged.truth = groundTruth.compute(judged.frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.aliasingRadius = kBoundaryPixels;
  options.contactDistance = report::contactDistanceFor(scene);
  judged.classification = report::classify(judged.frame, judged.truth, request.lights, options);
  return judged;
}

// Each covered pixel's closed-form shadow.
std::vector<test::Analytic> analyticShadow(const Frame& frame) {
  std::vector<test::Analytic> shadow(frame.position.size(), test::Analytic::Lit);
  for (size_t p = 0; p < frame.position.size(); ++p) {
    if (frame.position[p].w > 0.0f)
      shadow[p] = fixture().visibility(glm::dvec3(frame.position[p]), frame.meshId[p]);
  }
  return shadow;
}

// Whether a covered pixel within `radius` (Chebyshev) of (x, y) has the
// other closed-form state, or an undecided one.
bool nearAnalyticBoundary(const Frame& frame, const std::vector<test::Analytic>& shadow, int x, int y, int radius) {
  const test::Analytic here = shadow[size_t(y) * size_t(frame.width) + size_t(x)];
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= frame.width || ny >= frame.height) continue;
      const size_t q = size_t(ny) * size_t(frame.width) + size_t(nx);
      if (frame.position[q].w > 0.0f && shadow[q] != here) return true;
    }
  }
  return false;
}

// Acne on the slanted receiver, and how many of its pixels are judged.
std::pair<int64_t, int64_t> rampAcne(const Judged& judged) {
  int64_t acne = 0, counted = 0;
  for (size_t p = 0; p < judged.frame.meshId.size(); ++p) {
    if (judged.frame.meshId[p] != test::SquareOccluderScene::kRamp) continue;
    const report::PixelClass c = judged.classification.pixelClass[p];
    counted += c >= report::PixelClass::CorrectLit;
    acne += c == report::PixelClass::FalseShadowAcne;
  }
  return {acne, counted};
}

const std::vector<std::string> kNoBias = {"constant_bias=0", "slope_bias=0", "offset_units=0"};

std::vector<std::string> with(std::vector<std::string> sets, const std::vector<std::string>& more) {
  sets.insert(sets.end(), more.begin(), more.end());
  return sets;
}

// ---- The fixture is what it claims ------------------------------------------------

// The Embree truth agrees with the closed form wherever floats can decide
// it, and the camera sees the ground both shadowed and lit, and the ramp.
TEST(SquareOccluderScene, TruthIsTheClosedFormShadow) {
  const Judged judged = judge({});
  const std::vector<test::Analytic> shadow = analyticShadow(judged.frame);
  size_t shadowedGround = 0, litGround = 0, ramp = 0, undecided = 0;
  for (size_t p = 0; p < shadow.size(); ++p) {
    if (judged.frame.position[p].w <= 0.0f || judged.truth.primaryMismatch[p]) continue;
    // Faces turned away from the light are dark whatever their rays meet.
    if (glm::dot(glm::dvec3(judged.frame.normal[p]), fixture().lightDirection) >= 0.0) continue;
    if (shadow[p] == test::Analytic::Ambiguous) {
      ++undecided;
      continue;
    }
    EXPECT_EQ(judged.truth.visibility[p] == 0.0f, shadow[p] == test::Analytic::Shadowed)
        << "pixel " << p << " of mesh " << judged.frame.meshId[p] << " at " << judged.frame.position[p].x << ", "
        << judged.frame.position[p].y << ", " << judged.frame.position[p].z;
    const int mesh = judged.frame.meshId[p];
    shadowedGround += mesh == test::SquareOccluderScene::kGround && shadow[p] == test::Analytic::Shadowed;
    litGround += mesh == test::SquareOccluderScene::kGround && shadow[p] == test::Analytic::Lit;
    ramp += mesh == test::SquareOccluderScene::kRamp;
  }
  EXPECT_GT(shadowedGround, shadow.size() / 50);
  EXPECT_GT(litGround, shadow.size() / 4);
  EXPECT_GT(ramp, shadow.size() / 50);
  EXPECT_LT(undecided, shadow.size() / 1000);
}

// ---- Biases ------------------------------------------------------------------------

// With a 4096 map and the default slope-scaled bias, under 0.5 % of the
// pixels are false, and every one of them is within two pixels of the
// closed-form shadow boundary.
TEST(ShadowMapBias, WellChosenBiasIsWrongOnlyAtTheBoundary) {
  const Judged judged = judge({"size=4096", "constant_bias=0.01", "slope_bias=1.5", "offset_units=2"});
  const report::ClassCounts& counts = judged.classification.counts;
  EXPECT_LT(counts.falsePercent(), 0.5);
  const std::vector<test::Analytic> shadow = analyticShadow(judged.frame);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const size_t p = size_t(y) * size_t(kWidth) + size_t(x);
      if (!report::isFalse(judged.classification.pixelClass[p])) continue;
      EXPECT_TRUE(nearAnalyticBoundary(judged.frame, shadow, x, y, kBoundaryPixels))
          << "false pixel (" << x << ", " << y << ") is "
          << report::pixelClassName(judged.classification.pixelClass[p]) << ", far from the boundary";
    }
  }
}

TEST(ShadowMapBias, ZeroBiasGivesAcneOnTheSlantedReceiver) {
  const Judged judged = judge(with(kNoBias, {"size=1024"}));
  const auto [acne, counted] = rampAcne(judged);
  ASSERT_GT(counted, 0);
  EXPECT_GT(double(acne), kLargeAcneFraction * double(counted));
}

// A constant bias of 2 world units carries every receiver past the
// occluder, 0.5 above the ground: its whole shadow leaks light, and the
// occluder is within the contact distance, so it is peter-panning.
TEST(ShadowMapBias, HugeBiasGivesPeterPanning) {
  const Judged judged = judge({"size=1024", "constant_bias=2"});
  const report::ClassCounts& counts = judged.classification.counts;
  EXPECT_GT(counts.falseLightContact, (counts.correctShadowed + counts.falseLight()) / 2);
  EXPECT_EQ(counts.falseShadowAcne, 0);
}

// Receiver-plane depth bias alone (no constant, slope or units bias, a tiny
// epsilon) removes at least 95 % of the acne of no bias at all. On the
// slanted receiver the only acne left is at the crease where it meets the
// ground: there a texel centre within half a texel diagonal of the point
// (a long way along the ramp, which the light grazes) holds the ground,
// above the ramp's plane extended, which no receiver plane can know of.
TEST(ShadowMapBias, ReceiverPlaneBiasRemovesMostAcne) {
  const test::SquareOccluderScene& square = fixture();
  const glm::dvec3 upTheRamp = glm::normalize(square.rampUp);
  const double cosine = -glm::dot(glm::normalize(glm::cross(square.rampUp, square.rampAlong)), square.lightDirection);
  for (const int size : {512, 2048}) {
    const std::string sizeSet = "size=" + std::to_string(size);
    const Judged plain = judge(with(kNoBias, {sizeSet}));
    const Judged plane = judge(with(kNoBias, {sizeSet, "receiver_plane=1"}));
    EXPECT_LT(plane.classification.counts.falseShadowAcne, plain.classification.counts.falseShadowAcne / 20) << size;
    EXPECT_LT(plane.classification.counts.falsePercent(), 1.0) << size;
    const double creaseReach = 0.5 * std::sqrt(2.0) * fitLightView(square.scene, square.scene.lights[0], size).texelWorldSize / cosine;
    for (size_t p = 0; p < plane.frame.meshId.size(); ++p) {
      if (plane.frame.meshId[p] != test::SquareOccluderScene::kRamp) continue;
      if (plane.classification.pixelClass[p] != report::PixelClass::FalseShadowAcne) continue;
      const double fromCrease = glm::dot(glm::dvec3(plane.frame.position[p]) - square.rampCorner, upTheRamp);
      EXPECT_LE(fromCrease, creaseReach) << "size " << size << ", pixel " << p;
    }
  }
}

// The gradient is the plane's: every point of the receiver's plane lands in
// the map at the depth it predicts (orthographic and perspective lights).
TEST(ShadowMapBias, ReceiverPlaneGradientPredictsThePlanesDepth) {
  const Scene& scene = fixture().scene;
  Light spot;
  spot.type = Light::Type::Spot;
  spot.position = {-3.0f, 9.0f, 2.0f};
  spot.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.2f));
  spot.outerConeAngle = 0.8f;
  const glm::vec3 pWorld(3.2f, 0.975f, 0.4f);  // on the ramp
  const glm::vec3 normal = glm::normalize(glm::vec3(0.6f, 0.8f, 0.0f));
  const glm::vec3 tangentA(0.0f, 0.0f, 1.0f), tangentB = glm::cross(normal, tangentA);
  for (const Light& light : {scene.lights[0], spot}) {
    const int size = 1024;
    const LightView view = fitLightView(scene, light, size);
    const std::optional<glm::vec2> gradient = receiverPlaneDepthGradient(view, size, pWorld, normal);
    ASSERT_TRUE(gradient);
    const std::optional<MapPoint> origin = toMap(view, size, pWorld);
    ASSERT_TRUE(origin);
    for (const glm::vec2 step : {glm::vec2(0.3f, 0.0f), glm::vec2(0.0f, -0.4f), glm::vec2(0.2f, 0.25f)}) {
      const std::optional<MapPoint> q = toMap(view, size, pWorld + step.x * tangentA + step.y * tangentB);
      ASSERT_TRUE(q);
      const float predicted = origin->depth + glm::dot(*gradient, glm::vec2(q->x - origin->x, q->y - origin->y));
      // Float window depths near 0.5 round to 3e-8; the texel positions to 3e-5 texels.
      EXPECT_NEAR(predicted, q->depth, 2e-6f) << int(light.type);
    }
  }
  // A plane holding the light's direction is seen edge-on: no gradient.
  const glm::vec3 edgeOn = glm::normalize(glm::cross(scene.lights[0].direction, glm::vec3(0.0f, 0.0f, 1.0f)));
  const LightView sun = fitLightView(scene, scene.lights[0], 512);
  EXPECT_FALSE(receiverPlaneDepthGradient(sun, 512, pWorld, edgeOn));
}

// ---- Fitting -----------------------------------------------------------------------

// The camera sees a few metres of the 80 m ground: fitted to it, the map's
// texels are several times smaller, every visible point is inside the map,
// and the frame is no worse against the truth than with the scene fit.
TEST(ShadowMapFit, CameraFitHasSmallerTexelsAndIsNoWorse) {
  const test::SquareOccluderScene& square = fixture();
  const Light& sun = square.scene.lights[0];
  const Camera& camera = square.scene.cameras[0];
  const int size = 1024;
  const LightView sceneFit = fitLightView(square.scene, sun, size);
  const LightView cameraFit = fitLightViewToCamera(square.scene, sun, camera, float(kWidth) / float(kHeight), size);
  EXPECT_LT(cameraFit.texelWorldSize, sceneFit.texelWorldSize / 2.0f);

  const Judged byScene = judge({"size=1024", "fit=scene"});
  const Judged byCamera = judge({"size=1024", "fit=camera"});
  for (size_t p = 0; p < byCamera.frame.position.size(); ++p) {
    if (byCamera.frame.position[p].w > 0.0f) {
      EXPECT_TRUE(toMap(cameraFit, size, glm::vec3(byCamera.frame.position[p]))) << "pixel " << p;
    }
  }
  EXPECT_LE(byCamera.classification.counts.falseTotal(), byScene.classification.counts.falseTotal());
  EXPECT_LT(byCamera.classification.counts.falsePercent(), 0.5);
}

// The camera-fitted box still reaches the casters: a caster far above the
// view, towards the light, shadows the visible ground.
TEST(ShadowMapFit, CameraFitHoldsCastersOutsideTheView) {
  test::SquareOccluderScene square;
  const glm::vec3 high = glm::vec3(0.0f, 0.5f, 0.0f) - 12.0f * square.scene.lights[0].direction;
  MeshInstance blocker;
  blocker.name = "high blocker";
  blocker.materialIndex = 0;
  test::square_occluder_detail::addBox(blocker, high - glm::vec3(1.0f, 0.05f, 1.0f), high + glm::vec3(1.0f, 0.05f, 1.0f));
  square.scene.meshes.push_back(blocker);
  square.scene.updateBounds();
  const LightView cameraFit = fitLightViewToCamera(square.scene, square.scene.lights[0], square.scene.cameras[0],
                                                   float(kWidth) / float(kHeight), 1024);
  const MeshInstance& added = square.scene.meshes.back();
  for (const glm::vec3& corner : {added.boundsMin, added.boundsMax}) {
    const std::optional<MapPoint> point = toMap(cameraFit, 1024, corner);
    ASSERT_TRUE(point);
    EXPECT_GE(point->depth, 0.0f);
  }
}

TEST(ShadowMapFit, PointAndSpotLightsKeepTheSceneFit) {
  const test::SquareOccluderScene& square = fixture();
  Light lamp;
  lamp.type = Light::Type::Point;
  lamp.position = {0.0f, 30.0f, 0.0f};
  Light spot = lamp;
  spot.type = Light::Type::Spot;
  for (const Light& light : {lamp, spot}) {
    const LightView a = fitLightView(square.scene, light, 512);
    const LightView b = fitLightViewToCamera(square.scene, light, square.scene.cameras[0], 1.6f, 512);
    EXPECT_EQ(a.clipFromWorld, b.clipFromWorld);
    EXPECT_EQ(a.texelWorldSize, b.texelWorldSize);
  }
}

// A camera looking away from the scene sees nothing of it: the scene fit.
TEST(ShadowMapFit, CameraSeeingNothingFallsBackToTheSceneFit) {
  const test::SquareOccluderScene& square = fixture();
  Camera away = square.scene.cameras[0];
  away.target = away.eye + glm::vec3(0.0f, 1.0f, 0.3f);
  const LightView a = fitLightView(square.scene, square.scene.lights[0], 512);
  const LightView b = fitLightViewToCamera(square.scene, square.scene.lights[0], away, 1.6f, 512);
  EXPECT_EQ(a.clipFromWorld, b.clipFromWorld);
}

TEST(ShadowMapBias, RefusesBadParameters) {
  const Scene& scene = fixture().scene;
  const Technique* technique = findTechnique("shadow-map");
  RenderContext context({1, 64});
  for (const char* set : {"receiver_plane=2", "receiver_plane=0.5", "plane_epsilon=-1", "fit=light", "fit="}) {
    EXPECT_THROW(technique->render(context, test::smallRequest(scene, 16, 16), technique->parse({set})), InputError)
        << set;
  }
}

}  // namespace
}  // namespace sl
