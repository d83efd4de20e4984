// The open and non-manifold meshes of the shadow-volume tests: a fan of
// triangles sharing one edge, and a scene with a single-sided quad facing
// away from the light and such a fan, over a ground (silhouette volumes fail
// there; Bergeron's counters do not).
#pragma once

#include <cmath>
#include <initializer_list>

#include <glm/glm.hpp>

#include "pipeline/scene.h"
#include "square_occluder_scene.h"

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

// A ground, a single-sided quad facing away from the light (it casts, but
// makes no volume unless unlit triangles do), and a fan of three lit fins
// sharing one edge (non-manifold), under a sun from above.
inline Scene openAndNonManifoldScene() {
  Scene scene;
  for (const glm::vec3 colour : {glm::vec3(0.7f), glm::vec3(0.8f, 0.2f, 0.1f), glm::vec3(0.2f, 0.4f, 0.9f)}) {
    Material material;
    material.baseColorFactor = glm::vec4(colour, 1.0f);
    scene.materials.push_back(material);
  }
  MeshInstance ground;
  ground.name = "ground";
  ground.materialIndex = 0;
  square_occluder_detail::addQuad(ground, {{{-40, 0, -40}, {40, 0, -40}, {40, 0, 40}, {-40, 0, 40}}}, {0, 1, 0});
  MeshInstance unlit;
  unlit.name = "unlit_quad";
  unlit.materialIndex = 1;
  square_occluder_detail::addQuad(unlit, {{{-3, 1.5f, -1}, {-1, 1.5f, -1}, {-1, 1.5f, 1}, {-3, 1.5f, 1}}},
                                        {0, -1, 0});
  MeshInstance fins = fan({-50, 0, 50});
  fins.name = "fan";
  fins.materialIndex = 2;
  // Turned a quarter about +y (z -> x, x -> -z): the shared edge runs from
  // (1, 1.5, 0) to (4, 1.5, 0), the fins reach towards -z, all lit.
  for (glm::vec3& p : fins.positions) p = glm::vec3(1.0f, 1.5f, 0.0f) + glm::vec3(3.0f * p.z, p.y, -p.x);
  scene.meshes = {ground, unlit, fins};

  Camera camera;
  camera.eye = {0.0f, 9.0f, 7.0f};
  camera.target = {0.0f, 0.0f, -0.5f};
  camera.farPlane = 100.0f;
  scene.cameras = {camera};
  Light sun;
  sun.type = Light::Type::Directional;
  sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
  scene.lights = {sun};
  scene.updateBounds();
  return scene;
}

}  // namespace sl::test
