#include "techniques/second_depth_shadow_map.h"

#include "techniques/depth_layers.h"

namespace sl {

std::vector<TechniqueParameter> SecondDepthShadowMapTechnique::parameters() const { return depthLayerParameters(); }

void SecondDepthShadowMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                           const ParameterSet& parameters, Frame& frame) const {
  const DepthLayerSettings settings = depthLayerSettings(parameters, name());
  renderDepthLayerShadows(context, request, settings, [](const DepthLayers& layers) -> LayerThreshold {
    return [&layers](int tx, int ty) { return layers.second.depthAt(tx, ty); };
  }, frame);
}

}  // namespace sl
