#include "techniques/midpoint_shadow_map.h"

#include "techniques/depth_layers.h"

namespace sl {

std::vector<TechniqueParameter> MidpointShadowMapTechnique::parameters() const { return depthLayerParameters(); }

void MidpointShadowMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                        const ParameterSet& parameters, Frame& frame) const {
  const DepthLayerSettings settings = depthLayerSettings(parameters, name());
  renderDepthLayerShadows(context, request, settings, [](const DepthLayers& layers) -> LayerThreshold {
    // Halfway between the layers; with no second surface, halfway to the far plane.
    return [&layers](int tx, int ty) { return 0.5f * (layers.first.depthAt(tx, ty) + layers.second.depthAt(tx, ty)); };
  }, frame);
}

}  // namespace sl
