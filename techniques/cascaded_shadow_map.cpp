#include "techniques/cascaded_shadow_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "pipeline/errors.h"
#include "techniques/shadow_map.h"
#include "techniques/unshadowed.h"

namespace sl {

namespace {

constexpr const char* kName = "cascaded-shadow-map";

// ---- Parameters -------------------------------------------------------------

bool flagParameter(const ParameterSet& parameters, std::string_view key) {
  const float value = parameters.number(key);
  if (value != 0.0f && value != 1.0f) throw InputError(std::string(kName) + ": " + std::string(key) + " must be 0 or 1");
  return value == 1.0f;
}

float rangeParameter(const ParameterSet& parameters, std::string_view key, float lo, float hi) {
  const float value = parameters.number(key);
  if (!(value >= lo && value <= hi)) {
    throw InputError(std::string(kName) + ": " + std::string(key) + " must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return value;
}

// The show_cascades tints, one per cascade.
constexpr std::array<glm::vec3, kMaxCascades> kCascadeTints = {{{1.0f, 0.2f, 0.2f},
                                                                {0.2f, 1.0f, 0.2f},
                                                                {0.25f, 0.4f, 1.0f},
                                                                {1.0f, 1.0f, 0.2f},
                                                                {1.0f, 0.2f, 1.0f},
                                                                {0.2f, 1.0f, 1.0f},
                                                                {1.0f, 0.6f, 0.1f},
                                                                {1.0f, 1.0f, 1.0f}}};
constexpr float kTintWeight = 0.4f;

std::array<glm::vec3, 8> boundsCorners(const Scene& scene) {
  std::array<glm::vec3, 8> corners;
  for (int corner = 0; corner < 8; ++corner) {
    corners[size_t(corner)] = glm::vec3((corner & 1) ? scene.boundsMax.x : scene.boundsMin.x,
                                        (corner & 2) ? scene.boundsMax.y : scene.boundsMin.y,
                                        (corner & 4) ? scene.boundsMax.z : scene.boundsMin.z);
  }
  return corners;
}

}  // namespace

std::vector<TechniqueParameter> CascadedShadowMapTechnique::parameters() const {
  std::vector<TechniqueParameter> all = {
      {"cascades", "4", "count", "cascades over the view frustum, 1 to 8"},
      {"split", "practical", "uniform|logarithmic|practical", "split scheme (Zhang et al. 2006)"},
      {"lambda", "0.5", "[0, 1]", "practical split: lambda * logarithmic + (1 - lambda) * uniform"},
      {"max_distance", "", "world units", "view depth the cascades reach; default the scene's farthest bounds corner"},
      {"blend", "0.1", "fraction of a slice", "zone at each slice's far end mixed with the next cascade"},
      {"stable", "1", "0|1", "1: bounding-sphere fit snapped to texels; 0: tight fit (shimmers)"},
      {"show_cascades", "0", "0|1", "tint the image by cascade (red, green, blue, yellow, magenta, cyan, orange, white)"},
  };
  // The map size and the biases mean what they mean for shadow-map (size per
  // cascade; normal offset in the cascade's texels); a little normal offset
  // by default, since a cascade's texels grow with its distance.
  for (TechniqueParameter parameter : ShadowMapTechnique().parameters()) {
    if (parameter.name == "normal_offset") parameter.defaultValue = "0.5";
    all.push_back(std::move(parameter));
  }
  return all;
}

CascadeSettings cascadeSettings(const ParameterSet& parameters) {
  CascadeSettings settings;
  const float cascades = parameters.number("cascades");
  if (!(cascades >= 1 && cascades <= float(kMaxCascades)) || cascades != std::floor(cascades)) {
    throw InputError(std::string(kName) + ": cascades must be a whole number in [1, 8]");
  }
  settings.cascades = int(cascades);
  settings.split = parseSplitScheme(parameters.text("split"));
  settings.lambda = rangeParameter(parameters, "lambda", 0.0f, 1.0f);
  if (!parameters.text("max_distance").empty()) {
    const float maxDistance = parameters.number("max_distance");
    if (!(maxDistance > 0.0f)) throw InputError(std::string(kName) + ": max_distance must be > 0 world units");
    settings.maxDistance = maxDistance;
  }
  settings.size = mapSizeParameter(parameters, kName);
  settings.blend = rangeParameter(parameters, "blend", 0.0f, 1.0f);
  settings.stable = flagParameter(parameters, "stable");
  settings.constantBias = parameters.number("constant_bias");
  settings.slopeBias = parameters.number("slope_bias");
  settings.offsetUnits = parameters.number("offset_units");
  settings.normalOffset = parameters.number("normal_offset");
  settings.showCascades = flagParameter(parameters, "show_cascades");
  return settings;
}

CascadeCamera cascadeCamera(const FrameRequest& request) {
  CascadeCamera camera;
  camera.viewFromWorld = request.camera.viewFromWorld();
  camera.tanHalfFovY = std::tan(0.5f * glm::radians(request.camera.fovYDegrees));
  camera.aspect = float(request.width) / float(request.height);
  camera.nearPlane = request.camera.nearPlane;
  return camera;
}

float sceneMaxDistance(const Scene& scene, const glm::vec3& eyeWorld, float nearPlane, float farPlane) {
  float farthest = 0.0f;
  for (const glm::vec3& pWorld : boundsCorners(scene)) farthest = std::max(farthest, glm::length(pWorld - eyeWorld));
  // A distance, not a view depth: the same however the camera turns. Rounded
  // up to whole steps of the diagonal, so that a small translation leaves the
  // splits (and with them every cascade's size) as they were.
  const float step = std::max(glm::length(scene.boundsMax - scene.boundsMin), 1e-3f) / kMaxDistanceSteps;
  const float rounded = std::ceil(farthest / step) * step;
  // Bounds beyond the float range (a hostile scene) give no finite distance:
  // then the far plane, or a million near planes for an infinite far plane.
  if (!std::isfinite(rounded)) {
    return std::isfinite(farPlane) ? std::max(farPlane, nearPlane * 2.0f) : nearPlane * 1e6f;
  }
  // A scene behind the camera still needs a non-empty range.
  return std::clamp(rounded, nearPlane * 2.0f, std::max(farPlane, nearPlane * 2.0f));
}

// ---- CascadedShadow -----------------------------------------------------------

namespace {

// What every cascade of a light shares, none of it depending on the camera:
// the light's frame, the scene's extent along the light (every caster of
// every cascade lies in it; a margin keeps the bounds' own faces inside) and
// its rectangle across the light.
struct LightFrame {
  glm::mat4 lightFromWorld{1.0f};
  DepthRange alongLight;
  LightRect sceneRect;
};

LightFrame lightFrame(const Scene& scene, const glm::vec3& direction) {
  LightFrame frame;
  frame.lightFromWorld = lightFromWorldBasis(direction);
  const std::array<glm::vec3, 8> corners = boundsCorners(scene);
  frame.sceneRect = lightRect(frame.lightFromWorld, corners);
  float lo = INFINITY, hi = -INFINITY;
  for (const glm::vec3& pWorld : corners) {
    lo = std::min(lo, glm::dot(pWorld, direction));
    hi = std::max(hi, glm::dot(pWorld, direction));
  }
  const float margin = 0.01f * std::max(hi - lo, 1e-3f);
  frame.alongLight = {lo - margin, hi + margin};
  return frame;
}

// The light view of one cascade. Stable: the sphere fit, unless the whole
// scene's rectangle is smaller (a slice wider than the scene gains nothing
// from its own box; the scene's is as fixed in the world). Not stable: the
// slice's corners' rectangle, clipped to the scene's.
LightView cascadeView(const CascadeCamera& camera, const LightFrame& light, const DepthRange& slice,
                      const CascadeSettings& settings) {
  const glm::mat4 worldFromView = glm::inverse(camera.viewFromWorld);
  const DepthRange& along = light.alongLight;
  LightBox box;
  if (settings.stable) {
    const SliceSphere sphere = sliceBoundingSphere(camera.tanHalfFovY, camera.aspect, slice.nearView, slice.farView);
    const glm::vec3 centreWorld = glm::vec3(worldFromView * glm::vec4(0.0f, 0.0f, -sphere.centreDepth, 1.0f));
    box = fitStableBox(light.lightFromWorld, centreWorld, sphere.radius, settings.size, along.nearView, along.farView);
    const glm::vec2 sceneExtent = light.sceneRect.extent();
    if (std::max(sceneExtent.x, sceneExtent.y) < 2.0f * box.halfX) {
      box = fitRectBox(light.lightFromWorld, light.sceneRect, settings.size, along.nearView, along.farView);
    }
  } else {
    const std::vector<glm::vec3> corners =
        sliceCorners(worldFromView, camera.tanHalfFovY, camera.aspect, slice.nearView, slice.farView);
    const LightRect rect = intersectRects(lightRect(light.lightFromWorld, corners), light.sceneRect);
    box = fitRectBox(light.lightFromWorld, rect, settings.size, along.nearView, along.farView);
  }
  return {box.clipFromWorld, box.texelWorldSize};
}

}  // namespace

void CascadedShadow::build(RenderContext& context, std::span<const DrawItem> items, const FrameRequest& request,
                           const Light& light, const CascadeSettings& settings, bool recordCasters) {
  light_ = light;
  camera_ = cascadeCamera(request);
  blend_ = settings.blend;
  constantBias_ = settings.constantBias;
  normalOffset_ = settings.normalOffset;
  raster::RenderState lightState;
  lightState.depth.testEnabled = true;
  lightState.polygonOffset = {true, settings.slopeBias, settings.offsetUnits};

  // Spot and point lights: one map holding the scene, for every depth.
  if (light.type != Light::Type::Directional) {
    splits_ = {camera_.nearPlane, std::numeric_limits<float>::infinity()};
    maps_.resize(1);
    renderLightDepthMap(context, items, fitLightView(*request.scene, light, settings.size), settings.size, lightState,
                        recordCasters, maps_[0]);
    return;
  }

  // Split the frustum, then fit and render each cascade.
  const float maxDistance = settings.maxDistance.value_or(
      sceneMaxDistance(*request.scene, request.camera.eye, camera_.nearPlane, request.camera.farPlane));
  splits_ = splitDistances(settings.split, settings.cascades, camera_.nearPlane, maxDistance, settings.lambda);
  const LightFrame frame = lightFrame(*request.scene, light.direction);
  maps_.resize(size_t(settings.cascades));
  for (int c = 0; c < settings.cascades; ++c) {
    const DepthRange slice = cascadeCoverage(splits_, c, settings.blend);
    renderLightDepthMap(context, items, cascadeView(camera_, frame, slice, settings),
                        settings.size, lightState, recordCasters, maps_[size_t(c)]);
  }
}

CascadeChoice CascadedShadow::choose(const glm::vec3& pWorld) const {
  return chooseCascade(splits_, camera_.viewDepth(pWorld), blend_);
}

float CascadedShadow::sample(int cascade, const glm::vec3& pWorld, const glm::vec3& normal, int32_t* caster) const {
  const LightDepthMap& map = maps_[size_t(cascade)];
  const glm::vec3 receiver = biasedReceiver(light_, map.view, pWorld, normal, constantBias_, normalOffset_);
  const std::optional<MapPoint> point = toMap(map.view, map.size, receiver);
  if (!point) return 1.0f;  // outside the cascade's box: lit
  const ShadowSample nearest = compareNearest(map, *point);
  if (caster && nearest.visibility == 0.0f) *caster = nearest.caster;
  return nearest.visibility;
}

float CascadedShadow::visibility(const glm::vec3& pWorld, const glm::vec3& normal, int32_t* caster) const {
  const CascadeChoice choice = choose(pWorld);
  if (choice.first < 0) return 1.0f;  // beyond the maximum distance
  // The caster reported is the heavier cascade's.
  const bool secondHeavier = choice.second >= 0 && choice.secondWeight > 0.5f;
  const float first = sample(choice.first, pWorld, normal, secondHeavier ? nullptr : caster);
  if (choice.second < 0) return first;
  const float second = sample(choice.second, pWorld, normal, secondHeavier ? caster : nullptr);
  return (1.0f - choice.secondWeight) * first + choice.secondWeight * second;
}

std::vector<int> cascadeIndexPerPixel(const Frame& frame, const CascadeCamera& camera, std::span<const float> splits) {
  std::vector<int> index(frame.position.size(), -1);
  for (size_t p = 0; p < index.size(); ++p) {
    if (frame.position[p].w <= 0.0f) continue;
    index[p] = chooseCascade(splits, camera.viewDepth(glm::vec3(frame.position[p])), 0.0f).first;
  }
  return index;
}

// ---- The technique -------------------------------------------------------------

namespace {

// show_cascades: each covered pixel mixed with its cascades' tints.
void tintByCascade(raster::Rasterizer& rasterizer, const CascadeCamera& camera, std::span<const float> splits,
                   float blend, Frame& frame) {
  const int width = frame.width;
  rasterizer.parallelFor(frame.height, [&](int y) {
    for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
      if (frame.position[p].w <= 0.0f) continue;
      const CascadeChoice choice = chooseCascade(splits, camera.viewDepth(glm::vec3(frame.position[p])), blend);
      if (choice.first < 0) continue;
      glm::vec3 tint = kCascadeTints[size_t(choice.first)];
      if (choice.second >= 0) tint = glm::mix(tint, kCascadeTints[size_t(choice.second)], choice.secondWeight);
      const glm::vec3 rgb = glm::mix(glm::vec3(frame.color[p]), tint, kTintWeight);
      frame.color[p] = glm::vec4(rgb, frame.color[p].a);
    }
  });
}

}  // namespace

void CascadedShadowMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                        const ParameterSet& parameters, Frame& frame) const {
  const CascadeSettings settings = cascadeSettings(parameters);
  const std::vector<DrawItem> items = makeDrawList(*request.scene);

  // Per light: the cascades, then every covered pixel's visibility.
  CascadedShadow shadow;
  std::optional<std::vector<float>> tintSplits;  // show_cascades: the first directional light's
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) -> ReceiverTest {
        shadow.build(context, items, request, light, settings, request.recordShadowCasters);
        if (settings.showCascades && !tintSplits && light.type == Light::Type::Directional) {
          tintSplits.emplace(shadow.splits().begin(), shadow.splits().end());
        }
        return [&](const glm::vec3& pWorld, const glm::vec3& normal) {
          ShadowSample sample;
          sample.visibility = shadow.visibility(pWorld, normal, &sample.caster);
          return sample;
        };
      },
      frame);
  if (tintSplits) tintByCascade(context.rasterizer, cascadeCamera(request), *tintSplits, settings.blend, frame);
}

}  // namespace sl
