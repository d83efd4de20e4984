// The scene as Embree 3 sees it, and the three ray queries the ground truth
// needs. Private to pipeline/truth/: nothing outside includes Embree.
//
// Geometry: one RTC_GEOMETRY_TYPE_TRIANGLE per MeshInstance, attached with
// geomID = mesh index, primID = triangle index, from a copy of the very
// world-space float positions the rasterizer draws. Meshes without triangles
// are not attached (their ids stay free). Scene flags: ROBUST (no traversal
// shortcuts that lose accuracy) and CONTEXT_FILTER_FUNCTION (every hit goes
// through our filter, below). Build quality MEDIUM: no spatial splits, but
// the filter does not rely on that (collected hits are deduplicated).
//
// Which hits count, decided in one filter for every query:
//   Camera rays (primary, mirror): what the G-buffer pass draws. Blended
//     materials are left out, back faces of single-sided materials are culled
//     (CCW front, glTF 2.0 §3.9.5), alpha-masked texels below the cutoff are
//     transparent (§3.9.4; the texture coordinate interpolated linearly across
//     the triangle, where the rasterizer interpolates perspective-correct: the
//     two may disagree at the cutoff's contour).
//   Light rays (shadow, crossings, area samples, ambient occlusion): every
//     triangle of either facing blocks light, blended ones fully (hard shadows
//     know no transmission); alpha-masked texels below the cutoff let light
//     through.
//   Rays leaving a surface point skip that point's own triangle (meshId,
//     primitiveId) by identity, not by an epsilon, and also every triangle
//     exactly coplanar with it (its three vertices on the own triangle's plane
//     in double arithmetic): a ray that leaves a plane meets it only at its
//     origin, so such a hit is the rounding of the origin near a shared edge,
//     never an occluder. The ray starts at the surface point itself, tnear 0.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/scene.h"

namespace sl::truth {

enum class RaySemantics { Camera, Light };

// The surface a ray leaves: its triangle is skipped (mesh -1: none).
struct RayOrigin {
  int32_t mesh = -1, primitive = -1;
};

struct RayHit {
  float t = 0.0f;  // along the ray's (unnormalised) direction
  int32_t mesh = -1, primitive = -1;
  bool frontFacesRay = false;  // the ray sees the triangle's CCW front face
  float u = 0.0f, v = 0.0f;    // barycentric weights of the triangle's 2nd and 3rd vertex
};

class EmbreeScene {
 public:
  explicit EmbreeScene(const Scene& scene);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  size_t meshCount() const;
  // Closest counted hit on [tnear, tfar] (mesh -1 when none). Exact ties in t
  // resolve in Embree's traversal order, fixed for one built scene.
  RayHit closest(const glm::vec3& org, const glm::vec3& dir, float tnear, float tfar, RaySemantics semantics,
                 const RayOrigin& origin) const;
  // Whether any counted hit lies on [0, tfar].
  bool occluded(const glm::vec3& org, const glm::vec3& dir, float tfar, const RayOrigin& origin) const;
  // Every counted hit on [0, tfar] (light semantics), each triangle once,
  // sorted by (t, mesh, primitive): independent of traversal order. A ray
  // through an edge or vertex shared by several triangles reports every one
  // of them that Embree reports (no merging).
  void allHits(const glm::vec3& org, const glm::vec3& dir, float tfar, const RayOrigin& origin,
               std::vector<RayHit>& hits) const;

  // CCW face normal (not normalised) of a triangle, from the stored positions.
  glm::vec3 faceNormal(int32_t mesh, int32_t primitive) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sl::truth
