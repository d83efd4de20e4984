#include "techniques/shadow_map.h"

#include "techniques/light_depth_map.h"

namespace sl {

std::vector<TechniqueParameter> ShadowMapTechnique::parameters() const {
  std::vector<TechniqueParameter> all = {{"size", "2048", "texels", "shadow map side"}};
  for (TechniqueParameter& p : depthBiasParameters()) all.push_back(std::move(p));
  return all;
}

void ShadowMapTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                                Frame& frame) const {
  const int size = mapSizeParameter(parameters, name());
  const DepthBias bias = depthBiasFrom(parameters);
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);
  const raster::RenderState lightState = lightPassState(bias);
  LightDepthMap map;
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) -> ReceiverTest {
        // Pass 1: the light's depth map. Pass 2: the nearest-texel test.
        renderLightDepthMap(context, items, fitLightView(scene, light, size), size, lightState,
                            request.recordShadowCasters, map);
        return [&](const glm::vec3& pWorld, const glm::vec3& normal) {
          const std::optional<MapPoint> point = receiverInMap(light, map, pWorld, normal, bias);
          return point ? compareNearest(map, *point) : ShadowSample{};  // outside the light's frustum: lit
        };
      },
      frame);
}

}  // namespace sl
