// dual-depth-shadow-map: shadow mapping based on dual depth layers (D.
// Weiskopf, T. Ertl, "Shadow Mapping Based on Dual Depth Layers",
// Eurographics 2003 short papers; the lecture's "Dual Depth Layer [Weiskopf
// and Ertl 04]"): both layers are kept and the receiver is compared against
// an adaptive depth between them. Our reading of that adaptive bias: the
// midpoint of the two layers, but never more than max_offset behind layer 1,
// so that a large gap between the layers (or no second surface) does not
// lift shadows off receivers just behind a caster, as the plain midpoint can.
//
// Passes:
//   1. The camera's G-buffer.
//   2. Per light, two depth passes from the light (techniques/depth_layers.h):
//      layer 1, the nearest surface; layer 2, the next one, peeled behind it.
//   3. Per visible point: moved by the optional biases, into the map; lit
//      when its window depth is at most
//        min((d1 + d2) / 2, depth of the point max_offset behind layer 1)
//      at its nearest texel. "Behind" is along the light's ray through the
//      texel centre (world distance, converted into the light pass's window
//      depth there, so it holds for orthographic and perspective maps).
// Rule where a texel has no second surface: d2 is the far plane (1), so the
// threshold is layer 1 plus max_offset.
// Parameters (units):
//   size            side of each layer, texels (default 2048)
//   max_offset      texels: the threshold lies at most this many map texel
//                   sizes (world size of one texel at the fitted volume's
//                   centre) behind layer 1 (default 4; nearest sampling's
//                   self-shadowing error on a surface at angle a to the light
//                   reaches about 0.71 tan(a) texels, so 4 covers slopes to ~80 degrees)
//   constant_bias   world units: the receiver moves this far towards the light (default 0)
//   normal_offset   texels: the receiver moves this many map texels along its normal (default 0)
// Expected artifacts: those of the midpoint where the layers are close (acne
// on thin objects); acne on surfaces steeper than max_offset allows; false
// light within max_offset behind a caster (contact); aliasing.
#pragma once

#include "techniques/technique.h"

namespace sl {

class DualDepthShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "dual-depth-shadow-map"; }
  std::string_view summary() const override {
    return "two depth layers, compared against their midpoint limited to a maximum offset (Weiskopf and Ertl 04)";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
