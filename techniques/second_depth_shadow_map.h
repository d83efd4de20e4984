// second-depth-shadow-map: Wang and Molnar's second-depth shadow map (Y. Wang,
// S. Molnar, "Second-Depth Shadow Mapping", UNC-CH TR94-019, 1994), as the
// lecture lists it under "Ameliorating the Bias": the map holds the second
// surface from the light. For closed objects that is the back face of the
// nearest object, so a lit front face is compared against a depth a whole
// object thickness behind it, and the precision problem moves to back faces,
// which face away from the light and are dark by Lambert's cosine anyway.
//
// Passes:
//   1. The camera's G-buffer.
//   2. Per light, two depth passes from the light (techniques/depth_layers.h):
//      layer 1, the nearest surface; layer 2, the next one, peeled behind it.
//   3. Per visible point: moved by the optional biases, into the map; lit
//      when its window depth is at most layer 2's at its nearest texel.
// Rule where a texel has no second surface: layer 2 holds the far plane (1),
// so the lone surface is lit.
// Parameters (units):
//   size            side of each layer, texels (default 2048)
//   constant_bias   world units: the receiver moves this far towards the light (default 0)
//   normal_offset   texels: the receiver moves this many map texels along its normal (default 0)
// Expected artifacts: it needs closed objects. Behind a single-sided or open
// caster (a wall of an open box, a plane) the shadowed receiver is itself the
// second layer and is lit: light leaking. Back faces near silhouettes (where
// the second layer is the back face itself) flicker between lit and shadowed:
// acne on back faces, hidden by the cosine unless they face the light. A
// receiver in contact with the caster's back face (a box on the ground) is
// compared against the back face: light leaking at contact; aliasing.
#pragma once

#include "techniques/technique.h"

namespace sl {

class SecondDepthShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "second-depth-shadow-map"; }
  std::string_view summary() const override {
    return "shadow map of the second surface from the light, peeled (Wang and Molnar 94); needs closed objects";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
