// environment-map: mirrors, curved or planar, reflecting a cube map rendered
// from one probe point (the lecture's "Reflections": environment mapping,
// "the env. map is assumed to have an infinite radius, such that only the
// reflection ray's direction (not origin) matters"; Blinn & Newell,
// "Texture and reflection in computer generated images", CACM 1976; cube
// maps: Greene, "Environment mapping and other applications of world
// projections", IEEE CG&A 1986; sampling as GL 4.5 §8.13).
//
// Passes (environment_probe.h): the `shadows` technique's frame; six renders
// of it from the probe into a cube map with a full mip chain; per mirror
// pixel, the camera ray reflected about the pixel's normal looks the cube
// map up by its direction alone, trilinear at lod = max(min_lod, footprint
// lod), the footprint being the angle to the neighbouring pixels' reflected
// directions in cube map texels; the mirror's own shading over it
// (mirror_opacity).
//
// Parameters: mirror (node names; default every metallic 1, roughness 0
// primitive), mirror_opacity (0.2), shadows (shadow-map), probe (x,y,z
// world units; default the centre of the mirrors' bounding box, moved off a
// planar mirror's plane to 1% of the scene's diagonal on the camera's side),
// size (face texels, power of two, 256), min_lod (mip levels, 0), normal
// (shading: interpolated vertex normals | face).
//
// Expected artifacts: exact only for a ray starting at the probe. Elsewhere
// the parallax is wrong, by the more the nearer the reflected surface is
// compared with the ray origin's distance from the probe: on a planar mirror
// neighbouring pixels' rays are parallel-shifted rather than turned, so the
// cube map moves too little between them and the reflection is smeared and
// misplaced (the lecture's "Environment maps do not work well for planar
// surfaces"); no self-reflection of a curved mirror; objects between the
// mirror and the probe are seen from the wrong side; blur from the mip
// chain at grazing angles, and by design with min_lod > 0.
#pragma once

#include "techniques/reflections/environment_probe.h"

namespace sl {

class EnvironmentMapTechnique : public EnvironmentProbeTechnique {
 public:
  std::string_view name() const override { return "environment-map"; }
  std::string_view summary() const override {
    return "mirrors reflect a cube map rendered from a probe point, by the reflected direction alone";
  }

 protected:
  EnvironmentLookup lookupFor(const FrameRequest& request, const ParameterSet& parameters,
                              const EnvironmentProbe& probe) const override;
};

}  // namespace sl
