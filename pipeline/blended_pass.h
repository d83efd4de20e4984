// Forward pass for alpha-blended materials (glTF 2.0 §3.9.4, alphaMode
// BLEND), drawn over a technique's shaded frame.
//
// Blended surfaces are left out of the G-buffer: a technique's shadow test
// speaks about the opaque surface behind them, which is what the ground
// truth judges too. They are then drawn back to front (by the distance of
// their bounds' centre to the eye) with "over" blending, depth-tested
// against the G-buffer depth without writing it, Lambert-lit with every
// light visible: shadows on blended surfaces are not computed.
#pragma once

#include <span>

#include "pipeline/frame.h"
#include "pipeline/passes.h"
#include "pipeline/render_context.h"

namespace sl {

// Does nothing when no item is blended.
void drawBlendedSurfaces(RenderContext& context, std::span<const DrawItem> items, const glm::mat4& clipFromWorld,
                         const glm::vec3& eyeWorld, std::span<const Light> lights, const raster::Framebuffer& gbuffer,
                         Frame& frame, const ClipPlane& clipPlane = ClipPlane(0.0f),
                         const ShadingOptions& options = {});

}  // namespace sl
