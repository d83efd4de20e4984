// What every reflection technique shares: which surfaces are mirrors, the
// reflection in a mirror's plane, and how a mirror pixel's final color is
// made from what it reflects.
//
// A mirror is a primitive whose glTF material says "perfect mirror"
// (metallicFactor 1 and roughnessFactor 0, glTF 2.0 §3.9.2: a metal's
// specular color is its base color, and roughness 0 is a perfectly sharp
// reflection), or one named with `--set mirror=NODE`.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/frame.h"
#include "pipeline/scene.h"
#include "techniques/technique.h"

namespace sl {

struct Mirror {
  int32_t meshId = -1;
  // The plane n . x + d = 0 with |n| = 1 and n on the side the mirror's
  // front faces look at. Zero for a curved mirror (environment maps only).
  glm::vec4 plane{0.0f};
  bool doubleSided = false;  // reflects on both sides
};

// glTF's perfect mirror: metallic 1, roughness 0.
bool isMirrorMaterial(const Material& material);

// The scene's mirrors: the meshes named in `named` (node names separated by
// commas; every instance of the name) if it is not empty, else every
// primitive with a mirror material. With requirePlanar, a mirror that is not
// planar is refused (InputError naming it and `technique`); otherwise a
// curved one has a zero plane. An unknown name is refused too.
std::vector<Mirror> findMirrors(const Scene& scene, std::string_view named, bool requirePlanar,
                                std::string_view technique);

// The parameters every reflection technique declares: mirror (node names),
// mirror_opacity and mirror_floor.
std::vector<TechniqueParameter> mirrorParameters();
// mirror_floor=Y: adds a mirror quad "mirror_floor_added" at height Y over
// the scene's horizontal bounds, facing up (a flooded level's still water),
// so that any scene can be given a reflective floor. A reflection
// technique's prepareScene calls it.
void addMirrorFloor(Scene& scene, const ParameterSet& parameters, std::string_view technique);
float mirrorOpacityParameter(const ParameterSet& parameters, std::string_view technique);

// The shadow technique a reflection technique's `shadows` parameter names:
// InputError for an unknown name or a reflection technique.
const Technique& shadowTechniqueParameter(const ParameterSet& parameters, std::string_view technique);

// The reflection in the plane n . x + d = 0 (|n| = 1): x - 2 (n . x + d) n,
// as a 4x4 matrix. For the plane z = 0 it is the lecture's S(1, 1, -1). It
// is an involution (R R = I) and has determinant -1: it turns
// counter-clockwise triangles clockwise, so front faces become back faces.
glm::mat4 reflectionMatrix(const glm::vec4& plane);
glm::vec3 reflectPoint(const glm::vec4& plane, const glm::vec3& point);
glm::vec3 reflectDirection(const glm::vec4& plane, const glm::vec3& direction);

// The camera seen in the mirror: eye, target and up reflected. Reflecting a
// camera's axes makes them left-handed; this right-handed camera at the
// same eye differs from it only by the sign of its x axis, so its image,
// mirrored left to right, is the reflected camera's image (the lecture's
// "reflect camera including camera axes").
Camera reflectCamera(const Camera& camera, const glm::vec4& plane);
// The light reflected too (position and direction).
Light reflectLight(const Light& light, const glm::vec4& plane);

// The plane turned so that `eye` is on its positive side (for double-sided
// mirrors and for the user clip plane that keeps what lies in front).
glm::vec4 planeFacing(const glm::vec4& plane, const glm::vec3& eye);

// The final color of every mirror pixel (frame.reflection's w = 1): the
// mirror's own shading over what it reflects, drawn semi-transparent as the
// lecture draws the ground plane: (1 - opacity) * reflection + opacity *
// color.
void composeMirrorPixels(raster::Rasterizer& rasterizer, float opacity, Frame& frame);

}  // namespace sl
