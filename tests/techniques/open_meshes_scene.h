// The open and non-manifold meshes of the shadow-volume tests: a fan of
// triangles sharing one edge, and the built-in scene of open and
// non-manifold casters (silhouette volumes fail there; Bergeron's counters
// do not).
#pragma once

#include <cmath>
#include <initializer_list>

#include <glm/glm.hpp>

#include "pipeline/default_scene.h"
#include "pipeline/scene.h"

namespace sl::test {

// Three triangles sharing the edge (0,0,0)-(0,0,1), each running it from
// (0,0,0) to (0,0,1), their third vertices at these angles about the z axis.
inline MeshInstance fan(std::initializer_list<float> anglesDegrees) {
  MeshInstance mesh;
  mesh.positions = {{0, 0, 0}, {0, 0, 1}};
  for (float angle : anglesDegrees) {
    const float radians = glm::radians(angle);
    mesh.indices.insert(mesh.indices.end(), {0, 1, uint32_t(mesh.positions.size())});
    mesh.positions.emplace_back(std::cos(radians), std::sin(radians), 0.0f);
  }
  mesh.normals.assign(mesh.positions.size(), glm::vec3(0, 0, 1));
  return mesh;
}

// The built-in open-meshes scene (pipeline/default_scene.h): a single-sided
// quad facing away from the sun (it casts, but makes no volume unless unlit
// triangles do), a fan of three lit fins sharing one edge (non-manifold)
// and an open box, over a ground.
inline Scene openAndNonManifoldScene() { return makeOpenMeshScene(); }

}  // namespace sl::test
