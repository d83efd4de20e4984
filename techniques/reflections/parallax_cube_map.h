// parallax-cube-map: the environment map of environment-map with a box
// proxy of the room, so that where a reflected ray meets the room, not only
// its direction, picks the texel (Lagarde & Zanuttini, "Local image-based
// lighting with parallax-corrected cubemaps", SIGGRAPH 2012 talk; Bjorke,
// "Image-based lighting", GPU Gems ch. 19, 2004; the lecture's "Parallax
// corrected cube maps fix this, but has its own problems").
//
// Passes: those of environment-map (environment_probe.h), with the lookup
// direction corrected: the ray from the pixel's world position along the
// reflected direction leaves the box at the far end of its slab interval;
// the cube map is sampled by the direction from the probe to that point.
// A pixel outside the box (beyond a 1e-4-of-the-diagonal tolerance), or a
// ray that does not leave it forwards, falls back to the reflected
// direction itself (plain environment mapping). The footprint LOD is taken
// from the corrected directions, so it shrinks with the parallax.
//
// Parameters: those of environment-map, plus box (minx,miny,minz,maxx,maxy,
// maxz world units; default the scene's bounding box).
//
// Expected artifacts: exact where the reflected surface lies on the box
// and is seen unoccluded from the probe (a closed box room); objects inside
// the room are projected onto its walls, so they are misplaced and
// stretched the more, the farther from the walls; the probe must see what
// the box's walls carry (a wall hidden from the probe reflects what hides
// it); a box smaller than the room cuts reflections short.
#pragma once

#include "techniques/reflections/environment_probe.h"

namespace sl {

class ParallaxCubeMapTechnique : public EnvironmentProbeTechnique {
 public:
  std::string_view name() const override { return "parallax-cube-map"; }
  std::string_view summary() const override {
    return "environment-map with a box proxy of the room: parallax-corrected cube map lookups";
  }
  std::vector<TechniqueParameter> parameters() const override;

 protected:
  EnvironmentLookup lookupFor(const FrameRequest& request, const ParameterSet& parameters,
                              const EnvironmentProbe& probe) const override;
};

// The corrected lookup direction: from the probe to where the ray from
// pWorld along reflectedWorld leaves the box [boxMin, boxMax]; the
// reflected direction itself when pWorld lies outside the box or the ray
// leaves it at t <= 0.
glm::vec3 parallaxCorrectedDirection(const glm::vec3& pWorld, const glm::vec3& reflectedWorld,
                                     const glm::vec3& probeWorld, const glm::vec3& boxMin, const glm::vec3& boxMax);

}  // namespace sl
