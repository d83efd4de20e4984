// midpoint-shadow-map: Woo's midpoint shadow map (A. Woo, "The Shadow Depth
// Map Revisited", Graphics Gems III, 1992), as the lecture lists it under
// "Ameliorating the Bias": the map holds the depth halfway between the first
// and the second surface seen from the light, so a lit surface is compared
// against a depth well behind itself and needs no bias.
//
// Passes:
//   1. The camera's G-buffer.
//   2. Per light, two depth passes from the light (techniques/depth_layers.h):
//      layer 1, the nearest surface; layer 2, the next one, peeled behind it.
//   3. Per visible point: moved by the optional biases, into the map; lit
//      when its window depth is at most (d1 + d2) / 2 at its nearest texel.
// Rule where a texel has no second surface: d2 is the far plane (1, the
// peeled layer's clear value), so the threshold lies halfway between the lone
// surface and the far plane, and that surface is lit.
// (For closed meshes layer 2 is the nearest back face, which a pass with
// front faces culled also gives; peeling finds it for open meshes too.)
// Parameters (units):
//   size            side of each layer, texels (default 2048)
//   constant_bias   world units: the receiver moves this far towards the light (default 0)
//   normal_offset   texels: the receiver moves this many map texels along its normal (default 0)
// Expected artifacts: acne where the two surfaces are close (thin objects,
// the midpoint then nearly touches the lit surface: on the default scene,
// the open box's floor lying in the ground plane) and at steep slopes; false
// light near contact and silhouettes, where a receiver's nearest texel holds
// a caster whose midpoint lies behind the receiver; aliasing.
#pragma once

#include "techniques/technique.h"

namespace sl {

class MidpointShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "midpoint-shadow-map"; }
  std::string_view summary() const override {
    return "shadow map of the depth halfway between the first and second surface from the light (Woo 92)";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
