// shadow-map: the basic two-pass shadow map (Williams 78), with the classic
// biases, as the lecture describes it ("Shadow Maps", "Bias").
//
// Passes:
//   1. Per light: a depth-only pass from the light into a size x size map
//      (directional: an orthographic frustum fitted to the scene's bounds,
//      or with fit=camera to what the camera sees of them, its near plane
//      at the bounds so every caster is in; spot: a perspective frustum of
//      the cone; point: a perspective frustum from the light that holds the
//      scene's bounds — one map, not a cube: points outside it are lit; for
//      both fit=camera is fit=scene), with the GL polygon offset of the
//      slope-scaled bias.
//   2. The camera's G-buffer. Each visible point is moved along its face
//      normal (normal offset) and towards the light (constant bias), then
//      transformed into the light's clip space; it is lit when its depth is
//      at most the map's depth at the texel it falls in (nearest texel).
//      With receiver_plane=1 (Isidoro 2006, "Shadow Mapping: GPU-based Tips
//      and Techniques", GDC: receiver plane depth bias) the depth compared
//      is the receiver's plane's depth at that texel's centre, where the
//      map sampled its caster (the plane through the point with its face
//      normal, projected into the map: d(depth)/d(texel x, y)), less
//      plane_epsilon: a planar receiver then meets its own depth exactly
//      instead of a neighbour's up to half a texel away.
// Parameters (units):
//   size            map side, texels (default 2048)
//   constant_bias   world units: the point moves this far towards the light (default 0.02)
//   slope_bias      GL polygon offset factor of the light pass (default 1.5)
//   offset_units    GL polygon offset units of the light pass, depth-resolution steps (default 2)
//   normal_offset   texels: the point moves this many map texels along its normal (default 0)
//   receiver_plane  0 or 1: receiver-plane depth bias off or on (default 0)
//   plane_epsilon   window depth (the map's [0, 1]): with receiver_plane=1, the
//                   extrapolated depth moves this much towards the light (default 1e-4:
//                   the rasterizer's depth of a plane, from vertices snapped to
//                   1/256 texel, and the extrapolated one differ by rounding; at 0
//                   acne returns, 27 % of zdm2's pixels)
//   fit             scene or camera: the light frustum's fitting (default scene)
// Expected artifacts: acne with too little bias, peter-panning (light leaking
// at contact) with too much, aliasing along shadow edges; false light
// outside the map for point lights. Receiver-plane bias leaves acne only
// where the texel centre falls on another face than the receiver's (creases,
// curved meshes) and can leak light where a caster touches its receiver
// within a texel; fit=camera shrinks the texels (less aliasing) when the
// camera sees part of the scene, and changes nothing when it sees all of it.
#pragma once

#include "techniques/technique.h"

namespace sl {

class ShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "shadow-map"; }
  std::string_view summary() const override {
    return "depth map from each light, compared per pixel, with constant, slope-scaled, normal-offset and "
           "receiver-plane bias, fitted to the scene or the camera";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
