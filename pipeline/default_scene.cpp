#include "pipeline/default_scene.h"

#include <glm/gtc/constants.hpp>

#include <array>
#include <cmath>

namespace sl {

namespace {

// ---- Builders ------------------------------------------------------------------

MeshInstance namedMesh(std::string name, int material) {
  MeshInstance mesh;
  mesh.name = std::move(name);
  mesh.materialIndex = material;
  return mesh;
}

// A rectangle facing `normal`, centred at `center`, with half sizes along
// `u` and along v = cross(normal, u). Since cross(u, v) = normal, the
// corners -u-v, +u-v, +u+v, -u+v run counter-clockwise seen from the front.
void addFace(MeshInstance& mesh, glm::vec3 center, glm::vec3 normal, glm::vec3 u, float halfU, float halfV) {
  const glm::vec3 v = glm::cross(normal, u);
  const uint32_t first = uint32_t(mesh.positions.size());
  const std::array<glm::vec2, 4> corners{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  for (glm::vec2 c : corners) {
    mesh.positions.push_back(center + c.x * halfU * u + c.y * halfV * v);
    mesh.normals.push_back(normal);
  }
  mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
}

// The six faces of an axis-aligned box as (normal, u) pairs: u is the next
// axis after the normal's, so each face's corners are exact box corners.
void addBoxFaces(MeshInstance& mesh, glm::vec3 center, glm::vec3 half, bool withTop) {
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0f, -1.0f}) {
      if (axis == 1 && sign > 0 && !withTop) continue;
      glm::vec3 normal(0.0f), u(0.0f);
      normal[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      const int vAxis = (axis + 2) % 3;
      const glm::vec3 faceCenter = center + normal * half[axis];
      addFace(mesh, faceCenter, normal, u, half[(axis + 1) % 3], half[vAxis]);
    }
  }
}

// UV sphere with shared vertices: one vertex per pole and `segments` per
// ring (the seam column is not duplicated), so edges match exactly.
MeshInstance makeSphere(glm::vec3 center, float radius, int segments, int rings, int material) {
  MeshInstance mesh = namedMesh("sphere", material);
  auto addVertex = [&](glm::vec3 direction) {
    mesh.positions.push_back(center + radius * direction);
    mesh.normals.push_back(direction);
  };
  addVertex({0.0f, 1.0f, 0.0f});  // north pole: vertex 0
  for (int r = 1; r < rings; ++r) {
    const float theta = glm::pi<float>() * float(r) / float(rings);
    for (int s = 0; s < segments; ++s) {
      const float phi = glm::two_pi<float>() * float(s) / float(segments);
      addVertex({std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)});
    }
  }
  addVertex({0.0f, -1.0f, 0.0f});  // south pole: last vertex
  const uint32_t south = uint32_t(mesh.positions.size() - 1);
  auto ring = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };

  // phi grows counter-clockwise seen from above, so (pole, s, s+1) faces out
  // at the north cap, and the south cap and quads follow the same rule.
  for (int s = 0; s < segments; ++s) {
    mesh.indices.insert(mesh.indices.end(), {0u, ring(1, s), ring(1, s + 1)});
    mesh.indices.insert(mesh.indices.end(), {south, ring(rings - 1, s + 1), ring(rings - 1, s)});
    for (int r = 1; r + 1 < rings; ++r) {
      const uint32_t a = ring(r, s), b = ring(r, s + 1), c = ring(r + 1, s + 1), d = ring(r + 1, s);
      mesh.indices.insert(mesh.indices.end(), {a, d, c, a, c, b});
    }
  }
  return mesh;
}

Material material(std::string name, glm::vec3 color, bool doubleSided = false) {
  Material m;
  m.name = std::move(name);
  m.baseColorFactor = glm::vec4(color, 1.0f);
  m.metallicFactor = 0.0f;
  m.roughnessFactor = 0.8f;
  m.doubleSided = doubleSided;
  return m;
}

}  // namespace

Scene makeDefaultScene() {
  Scene scene;
  enum : int { kGround, kRed, kGreen, kOrange, kBlue, kYellow };
  scene.materials = {material("ground", {0.6f, 0.6f, 0.6f}), material("red", {0.8f, 0.15f, 0.1f}),
                     material("green", {0.2f, 0.7f, 0.2f}),  material("orange", {0.9f, 0.5f, 0.1f}),
                     material("blue", {0.15f, 0.3f, 0.85f}), material("yellow", {0.9f, 0.8f, 0.2f}, true)};

  // Geometry, each mesh on or above the ground and apart from the others.
  MeshInstance ground = namedMesh("ground", kGround);
  addFace(ground, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 10.0f, 10.0f);
  MeshInstance tall = namedMesh("box_tall", kRed);
  addBoxFaces(tall, {-3.0f, 1.5f, -1.0f}, {0.75f, 1.5f, 0.75f}, true);
  MeshInstance cube = namedMesh("box_cube", kGreen);
  addBoxFaces(cube, {2.5f, 0.5f, 1.5f}, {0.5f, 0.5f, 0.5f}, true);
  MeshInstance floating = namedMesh("box_float", kOrange);
  addBoxFaces(floating, {0.0f, 3.0f, -3.0f}, {1.0f, 0.25f, 0.6f}, true);
  MeshInstance openBox = namedMesh("open_box", kYellow);
  addBoxFaces(openBox, {3.5f, 0.6f, -3.0f}, {0.8f, 0.6f, 0.8f}, false);
  scene.meshes = {ground, tall, cube, floating, makeSphere({0.0f, 1.0f, 1.5f}, 1.0f, 24, 16, kBlue), openBox};

  // View and lights.
  Camera camera;
  camera.eye = {0.0f, 9.0f, 14.0f};
  camera.target = {0.0f, 1.0f, 0.0f};
  camera.fovYDegrees = 45.0f;
  camera.nearPlane = 0.1f;
  camera.farPlane = 100.0f;
  camera.source = "default";
  scene.cameras.push_back(camera);

  Light lamp;
  lamp.type = Light::Type::Point;
  lamp.name = "lamp";
  lamp.position = {2.0f, 7.0f, 3.0f};
  Light sun;
  sun.type = Light::Type::Directional;
  sun.name = "sun";
  sun.direction = glm::normalize(glm::vec3(-0.4f, -1.0f, -0.3f));
  sun.position = -12.0f * sun.direction;
  scene.lights = {lamp, sun};

  scene.updateBounds();
  scene.log.push_back("built-in default scene");
  return scene;
}

}  // namespace sl
