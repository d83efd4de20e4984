// shadow-map: the basic two-pass shadow map (Williams 78), with the classic
// biases, as the lecture describes it ("Shadow Maps", "Bias").
//
// Passes:
//   1. Per light: a depth-only pass from the light into a size x size map
//      (directional: an orthographic frustum fitted to the scene's bounds;
//      spot: a perspective frustum of the cone; point: a perspective
//      frustum from the light that holds the scene's bounds — one map, not a
//      cube: points outside it are lit), with the GL polygon offset of the
//      slope-scaled bias.
//   2. The camera's G-buffer. Each visible point is moved along its face
//      normal (normal offset) and towards the light (constant bias), then
//      transformed into the light's clip space; it is lit when its depth is
//      at most the map's depth at the texel it falls in (nearest texel).
// Parameters (units):
//   size            map side, texels (default 2048)
//   constant_bias   world units: the point moves this far towards the light (default 0.02)
//   slope_bias      GL polygon offset factor of the light pass (default 1.5)
//   offset_units    GL polygon offset units of the light pass, depth-resolution steps (default 2)
//   normal_offset   texels: the point moves this many map texels along its normal (default 0)
// Expected artifacts: acne with too little bias, peter-panning (light leaking
// at contact) with too much, aliasing along shadow edges; false light
// outside the map for point lights.
#pragma once

#include "techniques/technique.h"

namespace sl {

class ShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "shadow-map"; }
  std::string_view summary() const override {
    return "depth map from each light, compared per pixel, with constant, slope-scaled and normal-offset bias";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
