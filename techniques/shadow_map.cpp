#include "techniques/shadow_map.h"

#include <algorithm>
#include <optional>
#include <string>

#include "pipeline/errors.h"
#include "techniques/light_depth_map.h"

namespace sl {

std::vector<TechniqueParameter> ShadowMapTechnique::parameters() const {
  std::vector<TechniqueParameter> all = {{"size", "2048", "texels", "shadow map side"}};
  for (TechniqueParameter& p : depthBiasParameters()) all.push_back(std::move(p));
  const std::vector<TechniqueParameter> own = {
      {"receiver_plane", "0", "0 or 1",
       "1: receiver-plane depth bias, the receiver's depth extrapolated along its plane to the texel centre"},
      {"plane_epsilon", "0.0001", "window depth (the map's [0, 1])",
       "receiver_plane=1 only: the extrapolated depth moves this much towards the light"},
      {"fit", "scene", "scene or camera",
       "light frustum: the whole scene, or (directional lights) what the camera sees of it"},
  };
  all.insert(all.end(), own.begin(), own.end());
  return all;
}

namespace {

struct MapTest {
  bool receiverPlane = false;
  float planeEpsilon = 0.0f;
};

MapTest mapTestParameters(const ParameterSet& parameters) {
  MapTest test;
  const float receiverPlane = parameters.number("receiver_plane");
  if (receiverPlane != 0.0f && receiverPlane != 1.0f) throw InputError("shadow-map: receiver_plane must be 0 or 1");
  test.receiverPlane = receiverPlane == 1.0f;
  test.planeEpsilon = parameters.number("plane_epsilon");
  if (!(test.planeEpsilon >= 0.0f)) throw InputError("shadow-map: plane_epsilon must be >= 0");
  return test;
}

// The `fit` parameter: true for "camera".
bool fitsCamera(const ParameterSet& parameters) {
  const std::string fit = parameters.text("fit");
  if (fit != "scene" && fit != "camera") throw InputError("shadow-map: fit must be 'scene' or 'camera', not '" + fit + "'");
  return fit == "camera";
}

LightView fittedView(bool fitCamera, const FrameRequest& request, const Light& light, int size) {
  if (!fitCamera) return fitLightView(*request.scene, light, size);
  const float aspect = float(request.width) / float(request.height);
  return fitLightViewToCamera(*request.scene, light, request.camera, aspect, size);
}

// The receiver's depth compared with texel (tx, ty): its own, or with the
// receiver-plane bias its plane's depth at the texel centre, less epsilon.
float comparedDepth(const MapTest& test, const LightDepthMap& map, const MapPoint& point, const glm::vec3& pWorld,
                    const glm::vec3& normal, const Texel& texel) {
  if (!test.receiverPlane) return point.depth;
  const std::optional<glm::vec2> gradient = receiverPlaneDepthGradient(map.view, map.size, pWorld, normal);
  if (!gradient) return point.depth - test.planeEpsilon;  // edge-on to the light: no plane to follow
  const glm::vec2 toCentre(float(texel.x) + 0.5f - point.x, float(texel.y) + 0.5f - point.y);
  return point.depth + glm::dot(*gradient, toCentre) - test.planeEpsilon;
}

}  // namespace

void ShadowMapTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                                Frame& frame) const {
  const int size = mapSizeParameter(parameters, name());
  const DepthBias bias = depthBiasFrom(parameters);
  const MapTest test = mapTestParameters(parameters);
  const bool fitCamera = fitsCamera(parameters);
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  LightDepthMap& map = context.scratch<LightDepthMap>("shadow-map");
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) -> ReceiverTest {
        // Pass 1: the light's depth map, every face casting, with the
        // polygon offset of the slope-scaled bias.
        renderLightDepthMap(context, items, fittedView(fitCamera, request, light, size), size, lightPassState(bias),
                            request.recordShadowCasters, map);
        // Pass 2, per receiver: biased, into the map, nearest texel.
        return [&](const glm::vec3& pWorld, const glm::vec3& normal) {
          const glm::vec3 receiver =
              biasedReceiver(light, map.view, pWorld, normal, bias.constantWorld, bias.normalOffsetTexels);
          const std::optional<MapPoint> point = toMap(map.view, size, receiver);
          if (!point) return ShadowSample{};  // outside the light's frustum: lit
          const Texel texel = nearestTexel(size, *point);
          if (comparedDepth(test, map, *point, receiver, normal, texel) <= map.depthAt(texel.x, texel.y)) {
            return ShadowSample{};
          }
          return ShadowSample{0.0f, map.casterAt(texel.x, texel.y)};
        };
      },
      frame);
}

}  // namespace sl
