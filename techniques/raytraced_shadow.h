// raytraced-shadow: hard shadows from Embree shadow rays (Whitted 1980, "An
// improved illumination model for shaded display": one shadow feeler per
// light; the lecture's "The future - ray traced shadows?"), cast from the
// camera's G-buffer through the project's ground truth (pipeline/truth/):
// the reference the rasterized techniques are measured against, rendered
// through the Technique interface like them.
//
// Passes:
//   1. The camera's G-buffer (pipeline/passes.h), as every technique draws it.
//   2. Per covered pixel and light: one shadow ray from the G-buffer's world
//      position to the light's centre (a directional light: along its
//      reverse direction, to infinity). The rays are the truth's own
//      (truth::GroundTruth::compute with light radius 0): they start at the
//      surface point itself (tnear 0) and skip the pixel's own triangle and
//      triangles coplanar with it by identity, not by an epsilon; every other
//      triangle blocks, either face, blended ones too; alpha-masked texels
//      below the cutoff let light through. So the visibility equals the
//      diff's truth bit for bit (when the diff judges hard shadows, its
//      default --light-radius 0).
//   3. Deferred Lambert shading and the blended surfaces, as everywhere.
// Parameters: none. The light is a point: hard shadows only.
// Expected artifacts: none against the hard-shadow truth (zero false
// pixels, on every scene); against an area-light truth (--light-radius > 0)
// its shadows are too hard: false pixels in every penumbra.
// Cost: the Embree scene is built anew for every frame (the technique keeps
// no state between renders: registry techniques are shared and const), then
// two rays per covered pixel and light (the truth's primary cross-check ray
// and the shadow ray).
#pragma once

#include "techniques/technique.h"

namespace sl {

class RaytracedShadowTechnique : public Technique {
 public:
  std::string_view name() const override { return "raytraced-shadow"; }
  std::string_view summary() const override {
    return "G-buffer, then one Embree shadow ray per pixel and light (the truth's rays): exact hard shadows";
  }
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
