// The depth-layer shadow maps (midpoint, second-depth, dual-depth) against
// the Embree truth on the default scene, judging the sun: no acne without
// bias where the plain shadow map has it everywhere; the peeled layer's
// properties on scenes with known depths; second-depth's light leaking
// behind the open box; determinism.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/depth_layers.h"
#include "technique_test_util.h"

namespace sl {
namespace {

// The default scene with its view and lights, and the index of its sun.
struct DefaultScene {
  Scene scene;
  int sun = -1;
  DefaultScene() : scene(makeDefaultScene()) {
    addDefaultViewAndLights(scene);
    const auto it = std::find_if(scene.lights.begin(), scene.lights.end(),
                                 [](const Light& light) { return light.type == Light::Type::Directional; });
    if (it != scene.lights.end()) sun = int(it - scene.lights.begin());
  }
};

// One technique's frame of the default scene judged for the sun, and the
// figures of the open box apart.
struct Judged {
  report::ClassCounts counts;
  int64_t acneOnOpenBox = 0;         // acne pixels on the open box itself
  int64_t falseLightByOpenBox = 0;   // false light where the truth's occluder is the open box
};

Judged judge(const DefaultScene& fixture, const char* technique, const std::vector<std::string>& sets) {
  const Technique* t = findTechnique(technique);
  const FrameRequest request = test::smallRequest(fixture.scene, 160, 100);
  RenderContext context({2, 32});
  const Frame frame = t->render(context, request, t->parse(sets));
  const truth::GroundTruth groundTruth(fixture.scene);
  const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.light = fixture.sun;
  options.contactDistance = report::contactDistanceFor(fixture.scene);
  const report::Classification classes = report::classify(frame, truth, request.lights, options);
  Judged judged;
  judged.counts = classes.counts;
  const int32_t openBox = int32_t(fixture.scene.findMesh("open_box") - fixture.scene.meshes.data());
  const size_t lightCount = request.lights.size();
  for (size_t p = 0; p < classes.pixelClass.size(); ++p) {
    const report::PixelClass c = classes.pixelClass[p];
    if (c == report::PixelClass::FalseShadowAcne && frame.meshId[p] == openBox) ++judged.acneOnOpenBox;
    const bool falseLight = c == report::PixelClass::FalseLightContact || c == report::PixelClass::FalseLightOther;
    if (falseLight && truth.blockerMesh[p * lightCount + size_t(fixture.sun)] == openBox) ++judged.falseLightByOpenBox;
  }
  return judged;
}

// The plain shadow map without any bias: the acne every depth-layer map is
// measured against.
const std::vector<std::string> kShadowMapNoBias = {"constant_bias=0", "slope_bias=0", "offset_units=0"};

// Essentially no acne: below this share of the counted pixels (0.5 %). The
// few that remain sit where two layers nearly touch (nearest-texel samples
// across a silhouette).
constexpr double kNoAcneFraction = 0.005;

TEST(DepthLayerShadowMaps, MidpointAndDualDepthHaveNoAcneWithoutBias) {
  const DefaultScene fixture;
  ASSERT_GE(fixture.sun, 0);
  const Judged plain = judge(fixture, "shadow-map", kShadowMapNoBias);
  ASSERT_GT(plain.counts.falseShadowAcne, plain.counts.counted / 5) << "the plain map has acne without bias";
  for (const char* technique : {"midpoint-shadow-map", "dual-depth-shadow-map"}) {
    const Judged layered = judge(fixture, technique, {"constant_bias=0", "normal_offset=0"});
    EXPECT_EQ(layered.counts.counted, plain.counts.counted) << technique;
    EXPECT_LT(double(layered.counts.falseShadowAcne), kNoAcneFraction * double(layered.counts.counted)) << technique;
    EXPECT_LT(layered.counts.falseShadowAcne * 100, plain.counts.falseShadowAcne) << technique;
    // And no shadow is lost for it: false light stays a handful of pixels.
    EXPECT_LT(double(layered.counts.falseLight()), kNoAcneFraction * double(layered.counts.counted)) << technique;
  }
}

// Second-depth compares lit front faces against the back faces behind them:
// no acne without bias. Behind the open box's single walls the shadowed
// ground is itself the second layer and gets lit: the light leaking the
// method is known for (it needs closed objects), which the midpoint does not
// show there.
TEST(DepthLayerShadowMaps, SecondDepthHasNoAcneButLeaksLightBehindTheOpenBox) {
  const DefaultScene fixture;
  ASSERT_GE(fixture.sun, 0);
  const Judged plain = judge(fixture, "shadow-map", kShadowMapNoBias);
  const Judged second = judge(fixture, "second-depth-shadow-map", {"constant_bias=0"});
  const Judged midpoint = judge(fixture, "midpoint-shadow-map", {"constant_bias=0"});
  EXPECT_LT(second.counts.falseShadowAcne * 100, plain.counts.falseShadowAcne);
  EXPECT_LT(double(second.counts.falseShadowAcne), kNoAcneFraction * double(second.counts.counted));
  EXPECT_GT(second.falseLightByOpenBox, 0);
  EXPECT_GT(second.falseLightByOpenBox, 2 * midpoint.falseLightByOpenBox);
}

// ---- The peeled layer --------------------------------------------------------

MeshInstance horizontalSquare(const char* name, float y, float half) {
  MeshInstance quad;
  quad.name = name;
  // Counter-clockwise seen from above (+Y).
  quad.positions = {{-half, y, -half}, {-half, y, half}, {half, y, half}, {half, y, -half}};
  quad.normals.assign(4, glm::vec3(0, 1, 0));
  quad.indices = {0, 1, 2, 0, 2, 3};
  return quad;
}

Light straightDownSun() {
  Light sun;
  sun.type = Light::Type::Directional;
  sun.direction = {0.0f, -1.0f, 0.0f};
  return sun;
}

DepthLayers renderLayers(const Scene& scene, const Light& light, int size, int threads) {
  const std::vector<DrawItem> items = makeDrawList(scene);
  RenderContext context({threads, 32});
  DepthLayers layers;
  renderDepthLayers(context, items, fitLightView(scene, light, size), size, true, layers);
  return layers;
}

// Window depths are comparable between the layers (same view), and the
// second is the next surface behind the first, or 1.
TEST(DepthLayers, SecondIsNeverInFrontOfTheFirstOnTheDefaultScene) {
  const DefaultScene fixture;
  const DepthLayers layers = renderLayers(fixture.scene, fixture.scene.lights[size_t(fixture.sun)], 512, 2);
  ASSERT_EQ(layers.first.depth.size(), layers.second.depth.size());
  int64_t twoSurfaces = 0;
  for (size_t t = 0; t < layers.first.depth.size(); ++t) {
    const float first = layers.first.depth[t], second = layers.second.depth[t];
    ASSERT_LE(first, second) << t;
    if (first < 1.0f && second < 1.0f) {
      ASSERT_LT(first, second) << t;  // peeled strictly behind
      ++twoSurfaces;
    }
    if (first == 1.0f) {
      ASSERT_EQ(second, 1.0f) << t;
    }
  }
  EXPECT_GT(twoSurfaces, 1000) << "the objects give the sun a second surface";
}

// Two squares, 1 apart, under a sun straight down: the orthographic light
// pass spans 3 bounding radii of depth (light_depth_map.cpp), so where both
// squares lie the layers differ by 1 / (3 r); where only the lower one lies
// the second layer is 1; beside both, the first is 1 too.
TEST(DepthLayers, TwoSquaresGiveTheirGapAndOneSquareGivesOne) {
  Scene scene;
  scene.materials = {Material{}};
  scene.meshes = {horizontalSquare("lower", 0.0f, 2.0f), horizontalSquare("upper", 1.0f, 1.0f)};
  for (MeshInstance& mesh : scene.meshes) mesh.materialIndex = 0;
  scene.updateBounds();
  const float radius = 0.5f * glm::length(scene.boundsMax - scene.boundsMin);
  const int size = 256;
  const DepthLayers layers = renderLayers(scene, straightDownSun(), size, 2);
  const glm::mat4 worldFromClip = glm::inverse(layers.first.view.clipFromWorld);
  int regions[3] = {0, 0, 0};
  for (int ty = 0; ty < size; ++ty) {
    for (int tx = 0; tx < size; ++tx) {
      // The texel centre's world x and z (orthographic: any depth will do).
      const glm::vec4 pWorld = worldFromClip * glm::vec4((float(tx) + 0.5f) / float(size) * 2.0f - 1.0f,
                                                         1.0f - (float(ty) + 0.5f) / float(size) * 2.0f, 0.0f, 1.0f);
      const float extent = std::max(std::abs(pWorld.x), std::abs(pWorld.z));
      const float margin = 2.0f * layers.first.view.texelWorldSize;  // away from the squares' edges
      const float first = layers.first.depthAt(tx, ty), second = layers.second.depthAt(tx, ty);
      if (extent < 1.0f - margin) {
        EXPECT_NEAR(second - first, 1.0f / (3.0f * radius), 1e-5f) << tx << "," << ty;
        EXPECT_EQ(layers.first.casterAt(tx, ty), 1);
        ++regions[0];
      } else if (extent > 1.0f + margin && extent < 2.0f - margin) {
        EXPECT_LT(first, 1.0f);
        EXPECT_EQ(second, 1.0f) << tx << "," << ty;
        EXPECT_EQ(layers.first.casterAt(tx, ty), 0);
        ++regions[1];
      } else if (extent > 2.0f + margin) {
        EXPECT_EQ(first, 1.0f);
        EXPECT_EQ(second, 1.0f);
        ++regions[2];
      }
    }
  }
  for (int count : regions) EXPECT_GT(count, 1000);
}

TEST(DepthLayers, ASingleSquareHasNoSecondLayer) {
  Scene scene;
  scene.meshes = {horizontalSquare("only", 0.0f, 2.0f)};
  scene.updateBounds();
  const DepthLayers layers = renderLayers(scene, straightDownSun(), 128, 2);
  int64_t covered = 0;
  for (size_t t = 0; t < layers.first.depth.size(); ++t) {
    covered += layers.first.depth[t] < 1.0f;
    EXPECT_EQ(layers.second.depth[t], 1.0f) << t;
  }
  EXPECT_GT(covered, 128 * 128 / 4);
}

// ---- Dual depth between its two limits ------------------------------------------

// With an unlimited offset the dual-depth threshold is the midpoint; with a
// zero offset it is layer 1 itself: the plain map's acne comes back.
TEST(DualDepthShadowMap, UnlimitedOffsetIsTheMidpointAndZeroOffsetIsThePlainMap) {
  const DefaultScene fixture;
  const FrameRequest request = test::smallRequest(fixture.scene, 120, 80);
  RenderContext context({2, 32});
  const Technique* dual = findTechnique("dual-depth-shadow-map");
  const Technique* midpoint = findTechnique("midpoint-shadow-map");
  const Frame unlimited = dual->render(context, request, dual->parse({"size=512", "max_offset=1e9"}));
  const Frame reference = midpoint->render(context, request, midpoint->parse({"size=512"}));
  EXPECT_EQ(unlimited.visibility, reference.visibility);
  const Judged zero = judge(fixture, "dual-depth-shadow-map", {"max_offset=0"});
  EXPECT_GT(zero.counts.falseShadowAcne, zero.counts.counted / 10);
}

TEST(DualDepthShadowMap, RefusesANegativeOffset) {
  const DefaultScene fixture;
  const Technique* dual = findTechnique("dual-depth-shadow-map");
  RenderContext context({1, 64});
  EXPECT_THROW(dual->render(context, test::smallRequest(fixture.scene, 16, 16), dual->parse({"max_offset=-1"})),
               InputError);
}

// ---- Every technique -------------------------------------------------------------

TEST(DepthLayerShadowMaps, IdenticalForEveryThreadCountAndRecordTheFirstLayersCaster) {
  const DefaultScene fixture;
  FrameRequest request = test::smallRequest(fixture.scene, 120, 80);
  request.recordShadowCasters = true;
  for (const char* name : {"midpoint-shadow-map", "second-depth-shadow-map", "dual-depth-shadow-map"}) {
    const Technique* technique = findTechnique(name);
    RenderContext one({1, 64}), three({3, 16});
    const Frame a = technique->render(one, request, technique->parse({"size=512"}));
    const Frame b = technique->render(three, request, technique->parse({"size=512"}));
    EXPECT_EQ(a.visibility, b.visibility) << name;
    EXPECT_EQ(a.shadowCaster, b.shadowCaster) << name;
    EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4))) << name;
    // A shadowed pixel names a mesh of the scene; a lit one names none.
    ASSERT_EQ(a.shadowCaster.size(), a.visibility.size()) << name;
    int64_t shadowed = 0;
    for (size_t i = 0; i < a.visibility.size(); ++i) {
      if (a.visibility[i] < 0.5f) {
        ++shadowed;
        EXPECT_GE(a.shadowCaster[i], 0) << name;
        EXPECT_LT(a.shadowCaster[i], int32_t(fixture.scene.meshes.size())) << name;
      } else {
        EXPECT_EQ(a.shadowCaster[i], -1) << name;
      }
    }
    EXPECT_GT(shadowed, 100) << name;
  }
}

TEST(DepthLayerShadowMaps, RefuseAnImpossibleSize) {
  const DefaultScene fixture;
  RenderContext context({1, 64});
  for (const char* name : {"midpoint-shadow-map", "second-depth-shadow-map", "dual-depth-shadow-map"}) {
    const Technique* technique = findTechnique(name);
    EXPECT_THROW(technique->render(context, test::smallRequest(fixture.scene, 16, 16), technique->parse({"size=8"})),
                 InputError)
        << name;
  }
}

}  // namespace
}  // namespace sl
