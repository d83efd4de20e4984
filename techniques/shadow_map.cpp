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
  // Pass 1 per light, the light's depth map; pass 2, the nearest-texel test.
  renderWithLightDepthMaps(context, request, mapSizeParameter(parameters, name()), depthBiasFrom(parameters),
                           compareNearest, frame);
}

}  // namespace sl
