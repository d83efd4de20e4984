#include "techniques/depth_layers.h"

#include <algorithm>


namespace sl {

void renderDepthLayers(RenderContext& context, std::span<const DrawItem> items, const LightView& view, int size,
                       bool recordCasters, DepthLayers& layers) {
  // One state for both passes: depth test LESS with writes, no offset, no
  // culling (every face casts, as every surface stops the truth's rays).
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  renderLightDepthMap(context, items, view, size, state, recordCasters, layers.first);
  renderLightDepthMap(context, items, view, size, state, false, layers.second, layers.first.depth);
}

std::vector<TechniqueParameter> depthLayerParameters() {
  return {
      {"size", "2048", "texels", "side of each depth layer"},
      {"constant_bias", "0", "world units", "the receiver moves this far towards the light before the test"},
      {"normal_offset", "0", "texels", "the receiver moves this many map texels along its normal"},
  };
}

DepthLayerSettings depthLayerSettings(const ParameterSet& parameters, std::string_view technique) {
  return {mapSizeParameter(parameters, technique), parameters.number("constant_bias"),
          parameters.number("normal_offset")};
}

void renderDepthLayerShadows(RenderContext& context, const FrameRequest& request, const DepthLayerSettings& settings,
                             const LayerThresholdForLight& thresholdForLight, Frame& frame) {
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);
  const int size = settings.size;
  DepthLayers& layers = context.scratch<DepthLayers>("depth-layers");
  LayerThreshold threshold;
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) -> ReceiverTest {
        // Both layers of this light, then the test of one receiver: biased,
        // into the map, nearest texel, against the technique's threshold.
        renderDepthLayers(context, items, fitLightView(scene, light, size), size, request.recordShadowCasters, layers);
        threshold = thresholdForLight(layers);
        return [&](const glm::vec3& pWorld, const glm::vec3& normal) {
          const LightView& view = layers.first.view;
          const glm::vec3 receiver =
              biasedReceiver(light, view, pWorld, normal, settings.constantBiasWorld, settings.normalOffsetTexels);
          const std::optional<MapPoint> point = toMap(view, size, receiver);
          if (!point) return ShadowSample{};  // outside the light's frustum: lit
          const Texel texel = nearestTexel(size, *point);
          if (point->depth <= threshold(texel.x, texel.y)) return ShadowSample{};
          return ShadowSample{0.0f, layers.first.casterAt(texel.x, texel.y)};
        };
      },
      frame);
}

}  // namespace sl
