#include "techniques/unshadowed.h"

#include "pipeline/blended_pass.h"
#include "pipeline/passes.h"

namespace sl {

glm::mat4 cameraClipFromWorld(const FrameRequest& request) {
  const float aspect = float(request.width) / float(request.height);
  return request.camera.clipFromView(aspect) * request.camera.viewFromWorld();
}

raster::Framebuffer& drawCameraGBuffer(RenderContext& context, const FrameRequest& request,
                                       std::span<const DrawItem> items, Frame& frame) {
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  drawGBuffer(context.rasterizer, gbuffer, items, cameraClipFromWorld(request), request.camera.eye, {},
              request.clipPlane);
  frameFromGBuffer(context.rasterizer, gbuffer, int(request.lights.size()), frame);
  return gbuffer;
}

void drawCameraBlendedSurfaces(RenderContext& context, const FrameRequest& request, std::span<const DrawItem> items,
                               const raster::Framebuffer& gbuffer, Frame& frame) {
  drawBlendedSurfaces(context, items, cameraClipFromWorld(request), request.camera.eye, request.lights, gbuffer, frame,
                      request.clipPlane);
}

void UnshadowedTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet&,
                                 Frame& frame) const {
  // Pass 1: G-buffer from the camera.
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);
  // Pass 2: shading, every light visible.
  shadeLambert(context.rasterizer, gbuffer, request.lights, frame);
  drawCameraBlendedSurfaces(context, request, items, gbuffer, frame);
}

}  // namespace sl
