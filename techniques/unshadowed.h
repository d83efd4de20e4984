// unshadowed: Lambert diffuse plus ambient, every light visible everywhere.
//
// Passes: (1) G-buffer of the scene from the camera; (2) deferred Lambert
// shading with visibility 1; (3) blended materials drawn over it. The baseline every shadow technique is compared
// against: its diff report shows every shadowed pixel as a false light.
#pragma once

#include <span>

#include "pipeline/passes.h"
#include "techniques/technique.h"

namespace sl {

class UnshadowedTechnique : public Technique {
 public:
  std::string_view name() const override { return "unshadowed"; }
  std::string_view summary() const override { return "Lambert plus ambient, no shadows (the baseline)"; }
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

// The camera's clip-from-world matrix for a request's image size.
glm::mat4 cameraClipFromWorld(const FrameRequest& request);

// The camera pass deferred techniques start with: the G-buffer of `items`
// into the context's "gbuffer" framebuffer, and `frame` made from it (every
// light visible, no casters). Returns the G-buffer for the shading passes.
raster::Framebuffer& drawCameraGBuffer(RenderContext& context, const FrameRequest& request,
                                       std::span<const DrawItem> items, Frame& frame);
// The blended surfaces over a deferred technique's shaded frame, seen from
// the request's camera through its clip plane (pipeline/blended_pass.h).
void drawCameraBlendedSurfaces(RenderContext& context, const FrameRequest& request, std::span<const DrawItem> items,
                               const raster::Framebuffer& gbuffer, Frame& frame);

}  // namespace sl
