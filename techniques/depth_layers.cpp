#include "techniques/depth_layers.h"

#include <algorithm>

#include "pipeline/blended_pass.h"
#include "techniques/unshadowed.h"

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
  raster::Rasterizer& rasterizer = context.rasterizer;
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);
  const int size = settings.size;

  // The camera's G-buffer first: the points to test.
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  drawGBuffer(rasterizer, gbuffer, items, clipFromWorld, request.camera.eye);
  frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), frame);
  const size_t lightCount = request.lights.size();
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (request.recordShadowCasters) frame.shadowCaster.assign(pixels * lightCount, -1);

  // Per light: both layers, then the test of every covered pixel (each row
  // writes only its own pixels: the same bytes for any thread count).
  DepthLayers layers;
  for (size_t l = 0; l < lightCount; ++l) {
    const Light& light = request.lights[l];
    renderDepthLayers(context, items, fitLightView(scene, light, size), size, request.recordShadowCasters, layers);
    const LayerThreshold threshold = thresholdForLight(layers);
    const LightView& view = layers.first.view;
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        const glm::vec3 receiver = biasedReceiver(light, view, glm::vec3(frame.position[p]), glm::vec3(frame.normal[p]),
                                                  settings.constantBiasWorld, settings.normalOffsetTexels);
        const std::optional<MapPoint> point = toMap(view, size, receiver);
        if (!point) continue;  // outside the light's frustum: lit
        // Nearest texel.
        const int tx = std::min(int(point->x), size - 1), ty = std::min(int(point->y), size - 1);
        const bool lit = point->depth <= threshold(tx, ty);
        frame.visibility[p * lightCount + l] = lit ? 1.0f : 0.0f;
        if (!lit && request.recordShadowCasters) frame.shadowCaster[p * lightCount + l] = layers.first.casterAt(tx, ty);
      }
    });
  }
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, clipFromWorld, request.camera.eye, request.lights, gbuffer, frame);
}

}  // namespace sl
