#include "techniques/unshadowed.h"

#include "pipeline/blended_pass.h"
#include "pipeline/passes.h"

namespace sl {

glm::mat4 cameraClipFromWorld(const FrameRequest& request) {
  const float aspect = float(request.width) / float(request.height);
  return request.camera.clipFromView(aspect) * request.camera.viewFromWorld();
}

void UnshadowedTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet&,
                                 Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  // Pass 1: G-buffer from the camera.
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  drawGBuffer(rasterizer, gbuffer, items, clipFromWorld, request.camera.eye);
  // Pass 2: shading, every light visible.
  frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), frame);
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, clipFromWorld, request.camera.eye, request.lights, gbuffer, frame);
}

}  // namespace sl
