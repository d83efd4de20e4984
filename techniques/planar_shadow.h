// planar-shadow: occluders projected onto a receiver plane and drawn dark,
// through the stencil so that overlapping projections darken only once.
//
// Source: Blinn, "Me and my (fake) shadow", IEEE CG&A 1988; the lecture's
// "Planar shadows: project the objects' triangles onto the plane and draw
// them with dark color".
//
// Passes:
//   1. G-buffer of the scene; the receiver writes stencil 1 where it is the
//      visible surface, everything else writes 0 (REPLACE on depth pass).
//   2. Per light: every occluder triangle, transformed by the planar
//      projection matrix M = (P.L) I - L P^T (plane P, homogeneous light L),
//      with depth test LEQUAL and a polygon offset towards the eye (the
//      projection is coplanar with the receiver), depth and color writes off,
//      stencil EQUAL 1 with INCR on pass: the first fragment at a pixel makes
//      it 2, the next ones fail EQUAL 1. Two user clip planes keep only the
//      parts of occluders between the plane and the light: the rest would
//      project as false "anti-shadows".
//   3. Visibility 0 where the stencil is 2, then deferred shading, then the
//      blended materials drawn over it (pipeline/blended_pass.h).
// Parameters: plane (node name; default: the lowest large horizontal planar
// mesh; prepareScene adds a floor under a scene that has none), offset_factor and
// offset_units (GL polygon offset of pass 2).
// Expected artifacts: shadows only on the receiver plane (every other
// receiver is a false light); none on the plane itself when the light is
// below it.
#pragma once

#include <optional>

#include "techniques/technique.h"

namespace sl {

class PlanarShadowTechnique : public Technique {
 public:
  std::string_view name() const override { return "planar-shadow"; }
  std::string_view summary() const override {
    return "occluders projected onto one receiver plane, darkened once through the stencil (Blinn 88)";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  // Adds a floor under the scene when no receiver is named and none is found.
  void prepareScene(Scene& scene, const ParameterSet& parameters) const override;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

// The plane n . x + d = 0 through a mesh, if all its vertices lie on one
// (within 1e-4 of its bounding-box diagonal); n follows its front faces.
std::optional<glm::vec4> planeOfMesh(const MeshInstance& mesh);

// Blinn's projection onto plane (n, d) from homogeneous light position
// (x, y, z, 1) for a point light or (-direction, 0) for a directional one.
glm::mat4 planarProjection(const glm::vec4& plane, const glm::vec4& lightHomogeneous);

}  // namespace sl
