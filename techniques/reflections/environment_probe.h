// What environment-map and parallax-cube-map share: the probe's parameters,
// the cube map rendered from the probe, and the per-pixel pass that looks a
// mirror pixel's reflected ray up in it. The two techniques differ only in
// the direction the cube map is sampled by (EnvironmentLookup).
//
// Per frame:
//   1. The cube map: six renders of the `shadows` technique from the probe
//      (cube_map.h), so its faces carry that technique's shadows.
//   2. The frame itself: the `shadows` technique from the camera.
//   3. Per mirror pixel (frame.meshId a mirror): the view ray eye -> pixel
//      position reflected about the pixel's normal (with normal=shading the
//      interpolated vertex normal, turned to the side of the G-buffer's face
//      normal, which faces the camera; with normal=face that face normal),
//      handed to the lookup for the direction to sample.
//   4. The LOD: the largest angle between the pixel's sample direction and
//      its right and lower neighbours' (left and upper at the image's or the
//      mirror's border), as cube map texels (CubeMap::footprintLod), clamped
//      below by min_lod: the lecture's lod = max(min_lod, lod_level).
//   5. Frame::reflection = the trilinear sample, w = 1 on mirror pixels;
//      then the mirror's own shading over it (composeMirrorPixels).
//
// Mirrors seen by the probe are drawn with their own shading in the cube map
// (one bounce, as planar-reflection's depth 1); a single-sided mirror is
// invisible from behind (the sphere, seen from its centre).
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "techniques/reflections/mirrors.h"
#include "techniques/technique.h"

namespace sl {

// mirror, mirror_opacity, shadows, probe, size, min_lod, normal.
std::vector<TechniqueParameter> environmentProbeParameters();

struct EnvironmentProbe {
  std::vector<Mirror> mirrors;
  float opacity = 0.2f;
  const Technique* shadows = nullptr;
  glm::vec3 probeWorld{0.0f};
  int size = 256;  // face texels a side
  float minLod = 0.0f;
  bool shadingNormal = true;
  float nearPlane = 0.01f;  // of the face cameras: 1e-3 of the scene's diagonal
};

// The parameters checked and the default probe placed (InputError naming
// the parameter): see environmentProbeParameters() for the rules. eyeWorld
// is the camera's: the side a planar mirror pushes the default probe to.
EnvironmentProbe environmentProbeFrom(const Scene& scene, const glm::vec3& eyeWorld, const ParameterSet& parameters,
                                     std::string_view technique);

// Three or six comma-separated finite numbers (probe, box); InputError
// naming the parameter otherwise.
std::vector<float> numberListParameter(const ParameterSet& parameters, std::string_view name, size_t count,
                                       std::string_view technique);

// The direction to sample the cube map by, for a reflected ray from pWorld
// along the unit direction reflectedWorld.
using EnvironmentLookup = std::function<glm::vec3(const glm::vec3& pWorld, const glm::vec3& reflectedWorld)>;

// Steps 1 to 5 above into `frame`.
void renderEnvironmentReflection(RenderContext& context, const FrameRequest& request, const EnvironmentProbe& probe,
                                 const EnvironmentLookup& lookup, Frame& frame);

// The base of both techniques: reflections drawn, the shadows technique's
// scene preparation, the probe's parameters, and the render by a lookup.
class EnvironmentProbeTechnique : public Technique {
 public:
  std::vector<TechniqueParameter> parameters() const override { return environmentProbeParameters(); }
  bool drawsReflections() const override { return true; }
  void prepareScene(Scene& scene, const ParameterSet& parameters) const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;

 protected:
  // The direction to sample by, for the probe and parameters of this frame.
  virtual EnvironmentLookup lookupFor(const FrameRequest& request, const ParameterSet& parameters,
                                      const EnvironmentProbe& probe) const = 0;
};

// The interpolated shading normal of the visible triangle at pWorld
// (barycentric weights of pWorld in it), unit length; the face normal for a
// degenerate triangle.
glm::vec3 shadingNormalAt(const MeshInstance& mesh, int triangle, const glm::vec3& pWorld);

}  // namespace sl
