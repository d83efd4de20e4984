#include "techniques/shadow_map.h"

#include <cmath>

#include "pipeline/blended_pass.h"
#include "pipeline/passes.h"
#include "techniques/light_depth_map.h"
#include "techniques/unshadowed.h"

namespace sl {

std::vector<TechniqueParameter> ShadowMapTechnique::parameters() const {
  return {
      {"size", "2048", "texels", "shadow map side"},
      {"constant_bias", "0.02", "world units", "the receiver moves this far towards the light before the test"},
      {"slope_bias", "1.5", "GL polygon offset factor", "slope-scaled bias of the light pass"},
      {"offset_units", "2", "depth-resolution steps", "GL polygon offset units of the light pass"},
      {"normal_offset", "0", "texels", "the receiver moves this many map texels along its normal"},
  };
}

void ShadowMapTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                                Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const int size = mapSizeParameter(parameters, name());
  const float constantBias = parameters.number("constant_bias");
  const float normalOffset = parameters.number("normal_offset");
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);

  // Pass 2 first: the camera's G-buffer, the points to test.
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  drawGBuffer(rasterizer, gbuffer, items, clipFromWorld, request.camera.eye);
  frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), frame);
  const size_t lightCount = request.lights.size();
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (request.recordShadowCasters) frame.shadowCaster.assign(pixels * lightCount, -1);

  // Pass 1, per light, then the test for every covered pixel. Every face
  // casts (no culling), as every surface stops the truth's shadow rays.
  raster::RenderState lightState;
  lightState.depth.testEnabled = true;
  lightState.polygonOffset = {true, parameters.number("slope_bias"), parameters.number("offset_units")};
  LightDepthMap map;
  for (size_t l = 0; l < lightCount; ++l) {
    const Light& light = request.lights[l];
    renderLightDepthMap(context, items, fitLightView(scene, light, size), size, lightState,
                        request.recordShadowCasters, map);
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        const glm::vec3 receiver = biasedReceiver(light, map.view, glm::vec3(frame.position[p]),
                                                  glm::vec3(frame.normal[p]), constantBias, normalOffset);
        const std::optional<MapPoint> point = toMap(map.view, size, receiver);
        if (!point) continue;  // outside the light's frustum: lit
        // Nearest texel.
        const int tx = std::min(int(point->x), size - 1), ty = std::min(int(point->y), size - 1);
        const bool lit = point->depth <= map.depthAt(tx, ty);
        frame.visibility[p * lightCount + l] = lit ? 1.0f : 0.0f;
        if (!lit && request.recordShadowCasters) frame.shadowCaster[p * lightCount + l] = map.casterAt(tx, ty);
      }
    });
  }
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, clipFromWorld, request.camera.eye, request.lights, gbuffer, frame);
}

}  // namespace sl
