// cascaded-shadow-map: the split schemes against their closed forms, the
// cascade choice and blending, the stable fit (texel snapping, rotation
// invariance), the technique against the Embree truth, determinism and
// parameter checks.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/cascade_measure.h"
#include "techniques/cascaded_shadow_map.h"
#include "technique_test_util.h"

namespace sl {
namespace {

// Float closed forms evaluated in double: relative error of a few ulps.
constexpr float kSplitTolerance = 1e-6f;

Scene defaultScene() {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  return scene;
}

std::vector<glm::vec3> boundsCorners(const Scene& scene) {
  std::vector<glm::vec3> corners;
  for (int corner = 0; corner < 8; ++corner)
    corners.push_back({(corner & 1) ? scene.boundsMax.x : scene.boundsMin.x,
                       (corner & 2) ? scene.boundsMax.y : scene.boundsMin.y,
                       (corner & 4) ? scene.boundsMax.z : scene.boundsMin.z});
  return corners;
}

size_t sunIndex(const Scene& scene) {
  for (size_t l = 0; l < scene.lights.size(); ++l)
    if (scene.lights[l].type == Light::Type::Directional) return l;
  return scene.lights.size();
}

// A request with the sun alone.
FrameRequest sunRequest(const Scene& scene, int width = 160, int height = 100) {
  FrameRequest request = test::smallRequest(scene, width, height);
  request.lights = {scene.lights[sunIndex(scene)]};
  return request;
}

// A walk-through view of the default scene, near the ground: visible depths
// from about 1.5 to 20 world units, where the near cascades are much finer
// than one map over the scene (the default view sees the scene whole, from
// afar, and its cascades are nearly the scene's box).
FrameRequest closeRequest(const Scene& scene, int width = 160, int height = 100) {
  FrameRequest request = sunRequest(scene, width, height);
  request.camera.eye = {1.0f, 1.8f, 8.5f};
  request.camera.target = {-1.0f, 0.8f, -4.0f};
  return request;
}

const Technique& csm() { return *findTechnique("cascaded-shadow-map"); }

// A frame, and the cascades of the request's first light as the technique
// built them for it.
struct Rendered {
  Frame frame;
  CascadedShadow shadow;
};

Rendered renderCascades(const FrameRequest& request, const std::vector<std::string>& sets) {
  RenderContext context({2, 32});
  const ParameterSet parameters = csm().parse(sets);
  Rendered rendered;
  rendered.frame = csm().render(context, request, parameters);
  rendered.shadow.build(context, makeDrawList(*request.scene), request, request.lights[0], cascadeSettings(parameters),
                        false);
  return rendered;
}

// ---- Split schemes ----------------------------------------------------------

TEST(CascadeSplits, MatchTheirClosedForms) {
  const float n = 0.1f, f = 50.0f;
  for (const int cascades : {1, 3, 4, 8}) {
    for (const float lambda : {0.0f, 0.3f, 0.5f, 1.0f}) {
      const std::vector<float> uniform = splitDistances(SplitScheme::Uniform, cascades, n, f, lambda);
      const std::vector<float> logarithmic = splitDistances(SplitScheme::Logarithmic, cascades, n, f, lambda);
      const std::vector<float> practical = splitDistances(SplitScheme::Practical, cascades, n, f, lambda);
      for (const auto* splits : {&uniform, &logarithmic, &practical}) {
        ASSERT_EQ(splits->size(), size_t(cascades) + 1);
        EXPECT_EQ(splits->front(), n);
        EXPECT_EQ(splits->back(), f);
        for (size_t i = 1; i < splits->size(); ++i) EXPECT_LT((*splits)[i - 1], (*splits)[i]);
      }
      for (int i = 0; i <= cascades; ++i) {
        const double t = double(i) / cascades;
        const double cUni = n + (f - n) * t, cLog = n * std::pow(double(f) / n, t);
        EXPECT_NEAR(uniform[size_t(i)], cUni, kSplitTolerance * cUni) << i;
        EXPECT_NEAR(logarithmic[size_t(i)], cLog, kSplitTolerance * cLog) << i;
        const double cPractical = lambda * cLog + (1.0 - lambda) * cUni;
        EXPECT_NEAR(practical[size_t(i)], cPractical, kSplitTolerance * cPractical) << i;
      }
    }
  }
  // The logarithmic scheme keeps a constant ratio between splits.
  const std::vector<float> log4 = splitDistances(SplitScheme::Logarithmic, 4, 1.0f, 16.0f, 0.5f);
  EXPECT_NEAR(log4[1], 2.0f, 1e-5f);
  EXPECT_NEAR(log4[2], 4.0f, 1e-5f);
  EXPECT_NEAR(log4[3], 8.0f, 1e-5f);
}

// ---- Cascade choice and blending -------------------------------------------

TEST(CascadeChoice, MonotoneWithDepthAndBlendsNearEachFarBorder) {
  const std::vector<float> splits = {1.0f, 2.0f, 4.0f, 8.0f};
  const float blend = 0.25f;
  int last = 0;
  for (float depth = 0.5f; depth < 8.0f; depth += 0.01f) {
    const CascadeChoice choice = chooseCascade(splits, depth, blend);
    ASSERT_GE(choice.first, last) << depth;
    last = choice.first;
    const float start = splits[size_t(choice.first)], end = splits[size_t(choice.first) + 1];
    if (depth >= splits[0]) {
      EXPECT_GE(depth, start);
      EXPECT_LT(depth, end);
    }
    // The zone: the last quarter of each slice but the last.
    const bool inZone = choice.first < 2 && depth > end - blend * (end - start);
    EXPECT_EQ(choice.second >= 0, inZone) << depth;
    if (inZone) {
      EXPECT_EQ(choice.second, choice.first + 1);
      EXPECT_NEAR(choice.secondWeight, (depth - (end - blend * (end - start))) / (blend * (end - start)), 1e-4f);
    }
  }
  EXPECT_EQ(chooseCascade(splits, 8.0f, blend).first, -1);  // beyond the maximum distance
  EXPECT_EQ(chooseCascade(splits, 1.9f, 0.0f).second, -1);  // no zone without blending
  // Cascade c covers its slice and the previous slice's zone.
  EXPECT_FLOAT_EQ(cascadeCoverage(splits, 0, blend).nearView, 1.0f);
  EXPECT_FLOAT_EQ(cascadeCoverage(splits, 2, blend).nearView, 3.5f);
  EXPECT_FLOAT_EQ(cascadeCoverage(splits, 2, blend).farView, 8.0f);
}

TEST(CascadedShadowMap, CascadeIndexPerPixelIsMonotoneWithViewDepth) {
  const Scene scene = defaultScene();
  const FrameRequest request = closeRequest(scene);
  const auto [frame, shadow] = renderCascades(request, {"size=256", "cascades=6", "split=uniform"});
  const CascadeCamera camera = cascadeCamera(request);
  const std::vector<int> index = cascadeIndexPerPixel(frame, camera, shadow.splits());
  std::vector<std::pair<float, int>> byDepth;
  for (size_t p = 0; p < index.size(); ++p) {
    if (frame.position[p].w <= 0.0f) {
      EXPECT_EQ(index[p], -1);
      continue;
    }
    byDepth.push_back({camera.viewDepth(glm::vec3(frame.position[p])), index[p]});
  }
  std::sort(byDepth.begin(), byDepth.end());
  std::set<int> used;
  for (size_t i = 1; i < byDepth.size(); ++i) EXPECT_LE(byDepth[i - 1].second, byDepth[i].second) << i;
  for (const auto& [depth, c] : byDepth) used.insert(c);
  EXPECT_GE(used.size(), 3u);  // the default view spans several slices
}

// ---- Fitting -----------------------------------------------------------------

TEST(CascadeFit, SliceSphereHoldsTheSliceAndIgnoresOrientation) {
  const float tanHalf = std::tan(glm::radians(22.5f));
  for (const auto& [n, f] : {std::pair{0.1f, 0.5f}, {0.1f, 30.0f}, {5.0f, 6.0f}, {20.0f, 100.0f}}) {
    const SliceSphere sphere = sliceBoundingSphere(tanHalf, 1.6f, n, f);
    for (const glm::vec3 eye : {glm::vec3(0, 0, 0), glm::vec3(3, -2, 7)}) {
      for (const glm::vec3 target : {glm::vec3(0, 0, -1), glm::vec3(1, 2, 0.5f)}) {
        const glm::mat4 worldFromView = glm::inverse(glm::lookAtRH(eye, eye + target, glm::vec3(0, 1, 0)));
        const glm::vec3 centre = glm::vec3(worldFromView * glm::vec4(0, 0, -sphere.centreDepth, 1));
        float farthest = 0.0f;
        for (const glm::vec3& corner : sliceCorners(worldFromView, tanHalf, 1.6f, n, f))
          farthest = std::max(farthest, glm::length(corner - centre));
        EXPECT_LE(farthest, sphere.radius * (1.0f + 1e-5f));
        EXPECT_GE(farthest, sphere.radius * (1.0f - 1e-4f));  // the smallest: a corner touches it
      }
    }
  }
}

TEST(CascadeFit, StableBoxSnapsToWholeTexels) {
  const glm::mat4 lightFromWorld = lightFromWorldBasis(glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f)));
  const glm::mat4 worldFromLight = glm::inverse(lightFromWorld);
  const int size = 512;
  const float radius = 5.0f, texel = 2.0f * radius / float(size - 1);
  // A centre at a texel corner, and the same moved by less than half a texel
  // along both map axes: the same box, bit for bit.
  const glm::vec3 atCorner = glm::vec3(worldFromLight * glm::vec4(37.0f * texel, -12.0f * texel, -20.0f, 1.0f));
  const glm::vec3 moved = atCorner + glm::vec3(worldFromLight * glm::vec4(0.3f * texel, -0.2f * texel, 0.7f, 0.0f));
  const LightBox a = fitStableBox(lightFromWorld, atCorner, radius, size, 0.0f, 50.0f);
  const LightBox b = fitStableBox(lightFromWorld, moved, radius, size, 0.0f, 50.0f);
  EXPECT_EQ(a.clipFromWorld, b.clipFromWorld);
  EXPECT_FLOAT_EQ(a.texelWorldSize, texel);
  // The box's centre is a whole number of texels, and the sphere fits.
  for (const float axis : {a.centre.x, a.centre.y}) EXPECT_NEAR(axis / texel, std::round(axis / texel), 1e-3f);
  EXPECT_GE(a.halfX, radius + 0.5f * texel * 0.999f);
  // The tight fit follows the points: moved points, another box.
  const std::vector<glm::vec3> points = {atCorner, atCorner + glm::vec3(3, 1, 0), atCorner + glm::vec3(0, 2, 2)};
  std::vector<glm::vec3> movedPoints = points;
  for (glm::vec3& p : movedPoints) p += moved - atCorner;
  EXPECT_NE(fitRectBox(lightFromWorld, lightRect(lightFromWorld, points), size, 0, 50).clipFromWorld,
            fitRectBox(lightFromWorld, lightRect(lightFromWorld, movedPoints), size, 0, 50).clipFromWorld);
}

// The cascades of two cameras: the second moved by `offset`.
struct TwoCameras {
  CascadedShadow before, after;
  Frame frame;  // from the first camera
};

TwoCameras cascadesBeforeAndAfter(const Scene& scene, const ParameterSet& parameters, const glm::vec3& offset,
                                  float panRadians) {
  const FrameRequest request = closeRequest(scene);
  RenderContext context({2, 32});
  TwoCameras two;
  two.frame = csm().render(context, request, parameters);
  const std::vector<DrawItem> items = makeDrawList(scene);
  const CascadeSettings settings = cascadeSettings(parameters);
  two.before.build(context, items, request, request.lights[0], settings, false);
  FrameRequest moved = request;
  moved.camera = cameraPath(request.camera, 2, offset, panRadians)[1];
  two.after.build(context, items, moved, request.lights[0], settings, false);
  return two;
}

// Frame points whose visibility in each cascade that covers them differs
// between the two sets of cascades.
int64_t pointsChangedPerCascade(const TwoCameras& two) {
  int64_t changed = 0;
  for (size_t p = 0; p < two.frame.position.size(); ++p) {
    if (two.frame.position[p].w <= 0.0f) continue;
    const glm::vec3 pWorld(two.frame.position[p]), normal(two.frame.normal[p]);
    const int c = two.before.choose(pWorld).first;
    if (c < 0) continue;
    changed += two.before.sample(c, pWorld, normal) != two.after.sample(c, pWorld, normal);
  }
  return changed;
}

TEST(CascadedShadowMap, StableCascadesIgnoreASubTexelCameraTranslation) {
  const Scene scene = defaultScene();
  const std::vector<std::string> common = {"size=512", "cascades=4", "normal_offset=0"};
  std::vector<std::string> stable = common, tight = common;
  stable.push_back("stable=1");
  tight.push_back("stable=0");
  // A fifth of the finest cascade's texel, sideways and forwards.
  const float finest = renderCascades(closeRequest(scene), stable).shadow.map(0).view.texelWorldSize;
  const glm::vec3 offset = glm::vec3(0.2f, 0.0f, -0.1f) * finest;

  const TwoCameras fixedGrid = cascadesBeforeAndAfter(scene, csm().parse(stable), offset, 0.0f);
  const TwoCameras following = cascadesBeforeAndAfter(scene, csm().parse(tight), offset, 0.0f);
  for (int c = 0; c < fixedGrid.before.cascadeCount(); ++c) {
    // Stable: the same texel grid in the world (a box moves by whole texels
    // or not at all) and the same depth range.
    const glm::mat4& a = fixedGrid.before.map(c).view.clipFromWorld;
    const glm::mat4& b = fixedGrid.after.map(c).view.clipFromWorld;
    // The light basis has its origin at the world's, so column 3 of
    // clipFromWorld is -centre / half, and half = size / 2 texels.
    for (int axis = 0; axis < 2; ++axis) {
      const float shiftTexels = (a[3][axis] - b[3][axis]) * 0.5f * 512.0f;
      EXPECT_NEAR(shiftTexels, std::round(shiftTexels), 1e-2f) << c;
    }
    EXPECT_EQ(a[2][2], b[2][2]) << c;
    EXPECT_EQ(a[3][2], b[3][2]) << c;
    EXPECT_EQ(fixedGrid.before.map(c).view.texelWorldSize, fixedGrid.after.map(c).view.texelWorldSize) << c;
  }
  EXPECT_EQ(pointsChangedPerCascade(fixedGrid), 0);
  EXPECT_GT(pointsChangedPerCascade(following), 0);
}

TEST(CascadedShadowMap, StableCascadesKeepTheirSizeWhenTheCameraTurns) {
  const Scene scene = defaultScene();
  const TwoCameras turned = cascadesBeforeAndAfter(scene, csm().parse({"size=256"}), glm::vec3(0.0f), 0.05f);
  for (int c = 0; c < turned.before.cascadeCount(); ++c) {
    EXPECT_EQ(turned.before.map(c).view.texelWorldSize, turned.after.map(c).view.texelWorldSize) << c;
  }
  const TwoCameras tight = cascadesBeforeAndAfter(scene, csm().parse({"size=256", "stable=0"}), glm::vec3(0), 0.05f);
  int resized = 0;
  for (int c = 0; c < tight.before.cascadeCount(); ++c)
    resized += tight.before.map(c).view.texelWorldSize != tight.after.map(c).view.texelWorldSize;
  EXPECT_GT(resized, 0);
}

// ---- Blending and the rendered frame ----------------------------------------

TEST(CascadedShadowMap, BlendedVisibilityMixesTheTwoCascades) {
  const Scene scene = defaultScene();
  const auto [frame, shadow] = renderCascades(closeRequest(scene), {"size=256", "blend=0.3", "split=uniform"});
  int64_t inZone = 0, mixed = 0;
  for (size_t p = 0; p < frame.position.size(); ++p) {
    if (frame.position[p].w <= 0.0f) continue;
    const glm::vec3 pWorld(frame.position[p]), normal(frame.normal[p]);
    const float v = frame.visibility[p];
    ASSERT_EQ(v, shadow.visibility(pWorld, normal)) << p;  // the frame is the cascades' answer
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
    const CascadeChoice choice = shadow.choose(pWorld);
    ASSERT_GE(choice.first, 0);
    const float first = shadow.sample(choice.first, pWorld, normal);
    if (choice.second < 0) {
      EXPECT_EQ(v, first) << p;
      continue;
    }
    ++inZone;
    const float second = shadow.sample(choice.second, pWorld, normal);
    EXPECT_FLOAT_EQ(v, (1.0f - choice.secondWeight) * first + choice.secondWeight * second) << p;
    mixed += v > 0.0f && v < 1.0f;
  }
  EXPECT_GT(inZone, 100);
  EXPECT_GT(mixed, 0);  // some zone pixel sees a shadow edge in one cascade only
}

TEST(CascadedShadowMap, ShowCascadesTintsByTheShadingCascade) {
  const Scene scene = defaultScene();
  const FrameRequest request = closeRequest(scene);
  RenderContext context({2, 32});
  const auto [plain, shadow] = renderCascades(request, {"size=256", "blend=0"});
  const Frame tinted = csm().render(context, request, csm().parse({"size=256", "blend=0", "show_cascades=1"}));
  EXPECT_EQ(plain.visibility, tinted.visibility);
  const std::vector<int> index = cascadeIndexPerPixel(plain, cascadeCamera(request), shadow.splits());
  // Cascade 0 red, 1 green, 2 blue, 3 yellow: mixed in at 40 %.
  const glm::vec3 tints[] = {{1.0f, 0.2f, 0.2f}, {0.2f, 1.0f, 0.2f}, {0.25f, 0.4f, 1.0f}, {1.0f, 1.0f, 0.2f}};
  for (size_t p = 0; p < index.size(); ++p) {
    if (index[p] < 0) {
      EXPECT_EQ(plain.color[p], tinted.color[p]);
      continue;
    }
    const glm::vec3 expected = glm::mix(glm::vec3(plain.color[p]), tints[index[p]], 0.4f);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(tinted.color[p][k], expected[k], 1e-6f) << p;
  }
}

// ---- Against the truth ----------------------------------------------------------

report::ClassCounts judgeSun(const FrameRequest& request, const Technique& technique,
                             const std::vector<std::string>& sets) {
  const Scene& scene = *request.scene;
  RenderContext context({2, 32});
  const Frame frame = technique.render(context, request, technique.parse(sets));
  const truth::GroundTruth groundTruth(scene);
  const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, {});
  report::ClassifyOptions options;
  options.contactDistance = report::contactDistanceFor(scene);
  return report::classify(frame, truth, request.lights, options).counts;
}

TEST(CascadedShadowMap, FewFalsePixelsOnTheDefaultSceneAndFewerThanOneMap) {
  const Scene scene = defaultScene();
  const Technique& shadowMap = *findTechnique("shadow-map");
  const report::ClassCounts whole = judgeSun(sunRequest(scene), csm(), {"size=512"});
  const report::ClassCounts close = judgeSun(closeRequest(scene), csm(), {"size=512"});
  const report::ClassCounts closeSingle = judgeSun(closeRequest(scene), shadowMap, {"size=512"});
  RecordProperty("false_percent_default_view", std::to_string(whole.falsePercent()));
  RecordProperty("false_percent_close_view", std::to_string(close.falsePercent()));
  // Measured 0.14 % and 0.05 % (160 x 100, 512-texel cascades); the bounds
  // leave a margin of about 3 and 5 for changes elsewhere in the pipeline.
  EXPECT_LT(whole.falsePercent(), 0.4);
  EXPECT_LT(close.falsePercent(), 0.25);
  EXPECT_LT(close.falseTotal(), closeSingle.falseTotal());
}

// ---- The range and the boxes -------------------------------------------------------

TEST(CascadedShadowMap, MaxDistanceEndsTheCascadesAndBeyondIsLit) {
  const Scene scene = defaultScene();
  const FrameRequest request = closeRequest(scene);
  const auto [frame, shadow] = renderCascades(request, {"size=256", "max_distance=6"});
  EXPECT_EQ(shadow.splits().back(), 6.0f);
  const CascadeCamera camera = cascadeCamera(request);
  int64_t beyond = 0, shadowedBeyond = 0;
  for (size_t p = 0; p < frame.position.size(); ++p) {
    if (frame.position[p].w <= 0.0f || camera.viewDepth(glm::vec3(frame.position[p])) < 6.0f) continue;
    ++beyond;
    shadowedBeyond += frame.visibility[p] < 1.0f;
  }
  EXPECT_GT(beyond, 1000);
  EXPECT_EQ(shadowedBeyond, 0);
  // The default reaches the farthest corner of the bounds, whichever way the camera looks.
  // (rounded up by less than one step of the diagonal).
  const float reach = sceneMaxDistance(scene, request.camera.eye, 0.1f, 100.0f);
  EXPECT_EQ(renderCascades(request, {"size=64"}).shadow.splits().back(), reach);
  float farthest = 0.0f;
  for (const glm::vec3& corner : boundsCorners(scene))
    farthest = std::max(farthest, glm::length(corner - request.camera.eye));
  EXPECT_GE(reach, farthest);
  EXPECT_LT(reach, farthest + glm::length(scene.boundsMax - scene.boundsMin) / kMaxDistanceSteps);
}

// A slice wider than the scene gets the scene's own box: no cascade is
// coarser than one map over the scene's light-space rectangle.
TEST(CascadedShadowMap, NoCascadeIsCoarserThanTheSceneBox) {
  const Scene scene = defaultScene();
  const Rendered rendered = renderCascades(sunRequest(scene), {"size=256"});
  const glm::mat4 lightFromWorld = lightFromWorldBasis(scene.lights[sunIndex(scene)].direction);
  const glm::vec2 extent = lightRect(lightFromWorld, boundsCorners(scene)).extent();
  const float sceneTexel = std::max(extent.x, extent.y) / 256.0f;
  int capped = 0;
  for (int c = 0; c < rendered.shadow.cascadeCount(); ++c) {
    EXPECT_LE(rendered.shadow.map(c).view.texelWorldSize, sceneTexel * (1.0f + 1e-5f)) << c;
    capped += std::abs(rendered.shadow.map(c).view.texelWorldSize - sceneTexel) <= 1e-5f * sceneTexel;
  }
  EXPECT_GE(capped, 1);  // the default view's far slice is wider than the scene
}

// ---- Point and spot lights ------------------------------------------------------

TEST(CascadedShadowMap, PointLightsUseTheBasicMap) {
  const Scene scene = defaultScene();
  FrameRequest request = test::smallRequest(scene, 120, 80);
  request.lights = {scene.lights[0]};
  ASSERT_EQ(request.lights[0].type, Light::Type::Point);
  RenderContext context({2, 32});
  const std::vector<std::string> sets = {"size=512", "constant_bias=0.03", "slope_bias=1", "offset_units=1",
                                         "normal_offset=0.5"};
  const Frame cascades = csm().render(context, request, csm().parse(sets));
  const Technique& shadowMap = *findTechnique("shadow-map");
  const Frame single = shadowMap.render(context, request, shadowMap.parse(sets));
  EXPECT_EQ(cascades.visibility, single.visibility);
}

// ---- Measurements -----------------------------------------------------------------

TEST(CascadeMeasure, TexelsPerPixelFollowsTheSliceDepths) {
  const Scene scene = defaultScene();
  const FrameRequest request = closeRequest(scene);
  const auto [frame, shadow] = renderCascades(request, {"size=512"});
  const CascadeCamera camera = cascadeCamera(request);
  const std::vector<CascadeSampling> sampling = texelsPerPixel(frame, camera, shadow);
  ASSERT_EQ(sampling.size(), 4u);
  int64_t pixels = 0;
  for (size_t c = 0; c < sampling.size(); ++c) {
    pixels += sampling[c].pixels;
    if (sampling[c].pixels == 0) continue;
    // A pixel at depth d spans 2 d tan(fov/2) / height: the median lies
    // between the slice's ends' ratios.
    const float perDepth = 2.0f * camera.tanHalfFovY / float(frame.height) / sampling[c].texelWorldSize;
    EXPECT_GE(sampling[c].medianTexelsPerPixel, shadow.splits()[c] * perDepth);
    EXPECT_LE(sampling[c].medianTexelsPerPixel, shadow.splits()[c + 1] * perDepth);
  }
  int64_t covered = 0;
  for (const glm::vec4& p : frame.position) covered += p.w > 0.0f;
  EXPECT_EQ(pixels, covered);
}

TEST(CascadeMeasure, StableCascadesShimmerLessUnderCameraMotion) {
  const Scene scene = defaultScene();
  const FrameRequest request = closeRequest(scene, 96, 64);
  RenderContext context({2, 32});
  const std::vector<Camera> path = cameraPath(request.camera, 8, glm::vec3(0.013f, 0.0f, 0.007f), 0.0f);
  const MotionFigures stable = measureCameraMotion(context, request, csm().parse({"size=256"}), 0, path);
  const MotionFigures tight = measureCameraMotion(context, request, csm().parse({"size=256", "stable=0"}), 0, path);
  ASSERT_EQ(stable.worldPointsChanged.size(), 7u);
  ASSERT_EQ(stable.pixelsChanged.size(), 7u);
  EXPECT_LT(stable.meanWorldPointsChanged(), tight.meanWorldPointsChanged());
  EXPECT_GT(tight.meanWorldPointsChanged(), 0.0);
}

// ---- Determinism and parameters -------------------------------------------------

TEST(CascadedShadowMap, IdenticalForEveryThreadCount) {
  const Scene scene = defaultScene();
  const FrameRequest request = test::smallRequest(scene, 120, 80);
  RenderContext one({1, 64}), three({3, 16});
  const ParameterSet parameters = csm().parse({"size=256", "show_cascades=1"});
  const Frame a = csm().render(one, request, parameters);
  const Frame b = csm().render(three, request, parameters);
  EXPECT_EQ(a.visibility, b.visibility);
  EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4)));
}

TEST(CascadedShadowMap, RefusesBadParameters) {
  const Scene scene = defaultScene();
  RenderContext context({1, 64});
  for (const char* set : {"cascades=0", "cascades=9", "cascades=2.5", "split=linear", "lambda=-0.1", "lambda=1.5",
                          "max_distance=-1", "max_distance=0", "max_distance=0.05", "blend=1.5", "blend=-0.1",
                          "stable=2", "show_cascades=0.5", "size=8", "size=100.5", "normal_offset=x"}) {
    EXPECT_THROW(csm().render(context, sunRequest(scene, 16, 16), csm().parse({set})), InputError) << set;
  }
}

}  // namespace
}  // namespace sl
