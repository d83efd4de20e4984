// The analytic square-occluder scene (issue 5): a thin square box floating
// above a large ground plane, a slanted ramp standing on the ground beside
// it, one directional light and a camera that sees a small part of the
// ground. Every shadow in it is known in closed form: a point is shadowed
// when its ray towards the light enters the box (a slab test) or crosses the
// ramp's parallelogram, so a test can tell how far a false pixel lies from
// the true shadow boundary without trusting any ray tracer.
//
// Layout (world units, +Y up):
//   ground    y = 0, x and z in [-40, 40], facing up (mesh 0)
//   occluder  x and z in [-1, 1], y in [0.98, 1.02]: a closed box (mesh 1)
//   ramp      lower edge on the ground at x = 4.5, z in [-6, -2], rising
//             towards -x to y = 1.5 at x = 2.5; it faces up and away from the
//             light (76 degrees from it): the slanted receiver (mesh 2)
//   light     travelling along (0.8, -1, 0.3), normalised (the ground is
//             40 degrees from it)
//   camera    on the +x side, looking down at the occluder's shadow and the
//             ramp: it sees about 15 m of the ground
#pragma once

#include <array>
#include <cmath>
#include <utility>

#include <glm/glm.hpp>

#include "pipeline/scene.h"

namespace sl::test {

enum class Analytic { Lit, Shadowed, Ambiguous };

struct SquareOccluderScene {
  static constexpr int kGround = 0, kOccluder = 1, kRamp = 2;  // mesh and material indices
  Scene scene;
  glm::dvec3 boxLo{-1.0, 0.98, -1.0}, boxHi{1.0, 1.02, 1.0};
  // The ramp: corner, the edge along the ground, the edge up the slope.
  glm::dvec3 rampCorner{4.5, 0.0, -6.0}, rampAlong{0.0, 0.0, 4.0}, rampUp{-2.0, 1.5, 0.0};
  glm::dvec3 lightDirection = glm::normalize(glm::dvec3(0.8, -1.0, 0.3));

  SquareOccluderScene();

  // The shadow at a surface point of mesh `receiver` in closed form. A ray
  // that passes within `margin` world units of an occluder's silhouette is
  // Ambiguous: float positions cannot decide it.
  Analytic visibility(const glm::dvec3& pWorld, int receiver, double margin = 1e-4) const;
};

namespace square_occluder_detail {

// A quad a, b, c, d (in cyclic order) facing `normal`, with flat normals.
inline void addQuad(MeshInstance& mesh, std::array<glm::vec3, 4> corners, const glm::vec3& normal) {
  if (glm::dot(glm::cross(corners[1] - corners[0], corners[2] - corners[0]), normal) < 0.0f)
    std::swap(corners[1], corners[3]);  // counter-clockwise seen from the front
  const uint32_t first = uint32_t(mesh.positions.size());
  for (const glm::vec3& c : corners) {
    mesh.positions.push_back(c);
    mesh.normals.push_back(normal);
  }
  mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
}

inline void addBox(MeshInstance& mesh, const glm::vec3& lo, const glm::vec3& hi) {
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      std::array<glm::vec3, 4> corners;
      const std::array<std::pair<bool, bool>, 4> uv{{{false, false}, {true, false}, {true, true}, {false, true}}};
      for (size_t k = 0; k < 4; ++k) {
        corners[k][axis] = side ? hi[axis] : lo[axis];
        corners[k][u] = uv[k].first ? hi[u] : lo[u];
        corners[k][v] = uv[k].second ? hi[v] : lo[v];
      }
      glm::vec3 normal(0.0f);
      normal[axis] = side ? 1.0f : -1.0f;
      addQuad(mesh, corners, normal);
    }
  }
}

inline MeshInstance named(const char* name, int material) {
  MeshInstance mesh;
  mesh.name = name;
  mesh.materialIndex = material;
  return mesh;
}

// Whether the ray p + t dir, t > 0, enters the box [lo, hi] (slab test).
inline bool rayEntersBox(const glm::dvec3& p, const glm::dvec3& dir, const glm::dvec3& lo, const glm::dvec3& hi) {
  double tNear = 0.0, tFar = INFINITY;
  for (int axis = 0; axis < 3; ++axis) {
    if (dir[axis] == 0.0) {
      if (p[axis] < lo[axis] || p[axis] > hi[axis]) return false;
      continue;
    }
    double t0 = (lo[axis] - p[axis]) / dir[axis], t1 = (hi[axis] - p[axis]) / dir[axis];
    if (t0 > t1) std::swap(t0, t1);
    tNear = std::max(tNear, t0);
    tFar = std::min(tFar, t1);
  }
  return tNear <= tFar;
}

// Whether the ray p + t dir, t > 0, crosses the parallelogram corner +
// s along + r up (s, r in [0, 1]) shrunk by `inset` world units (grown when
// negative).
inline bool rayCrossesParallelogram(const glm::dvec3& p, const glm::dvec3& dir, const glm::dvec3& corner,
                                    const glm::dvec3& along, const glm::dvec3& up, double inset) {
  const glm::dvec3 normal = glm::cross(along, up);
  const double denominator = glm::dot(normal, dir);
  if (denominator == 0.0) return false;
  const double t = glm::dot(normal, corner - p) / denominator;
  if (!(t > 0.0)) return false;
  const glm::dvec3 local = p + t * dir - corner;
  // along and up are perpendicular: the coordinates are projections.
  const double s = glm::dot(local, along) / glm::dot(along, along);
  const double r = glm::dot(local, up) / glm::dot(up, up);
  const double insetS = inset / glm::length(along), insetR = inset / glm::length(up);
  return s >= insetS && s <= 1.0 - insetS && r >= insetR && r <= 1.0 - insetR;
}

}  // namespace square_occluder_detail

inline SquareOccluderScene::SquareOccluderScene() {
  using namespace square_occluder_detail;
  for (const glm::vec3 colour : {glm::vec3(0.7f), glm::vec3(0.8f, 0.2f, 0.1f), glm::vec3(0.2f, 0.4f, 0.9f)}) {
    Material material;
    material.baseColorFactor = glm::vec4(colour, 1.0f);
    material.metallicFactor = 0.0f;
    scene.materials.push_back(material);
  }

  MeshInstance ground = named("ground", kGround);
  addQuad(ground, {{{-40, 0, -40}, {40, 0, -40}, {40, 0, 40}, {-40, 0, 40}}}, {0, 1, 0});
  MeshInstance occluder = named("occluder", kOccluder);
  addBox(occluder, glm::vec3(boxLo), glm::vec3(boxHi));
  MeshInstance ramp = named("ramp", kRamp);
  const glm::vec3 corner(rampCorner), along(rampAlong), up(rampUp);
  addQuad(ramp, {corner, corner + along, corner + along + up, corner + up}, glm::normalize(glm::cross(up, along)));
  scene.meshes = {ground, occluder, ramp};

  Camera camera;
  camera.eye = {7.0f, 10.0f, 3.0f};
  camera.target = {2.0f, 0.4f, -2.0f};
  camera.fovYDegrees = 45.0f;
  camera.nearPlane = 0.1f;
  camera.farPlane = 100.0f;
  camera.source = "square-occluder";
  scene.cameras = {camera};

  Light sun;
  sun.type = Light::Type::Directional;
  sun.name = "sun";
  sun.direction = glm::vec3(lightDirection);
  scene.lights = {sun};
  scene.updateBounds();
}

inline Analytic SquareOccluderScene::visibility(const glm::dvec3& pWorld, int receiver, double margin) const {
  using namespace square_occluder_detail;
  const glm::dvec3 towardsLight = -lightDirection;
  const glm::dvec3 grow(margin);
  bool surely = false, maybe = false;  // shadowed for sure; perhaps
  // A surface point's ray does not meet its own convex mesh again.
  if (receiver != kOccluder) {
    surely |= rayEntersBox(pWorld, towardsLight, boxLo + grow, boxHi - grow);
    maybe |= rayEntersBox(pWorld, towardsLight, boxLo - grow, boxHi + grow);
  }
  if (receiver != kRamp) {
    surely |= rayCrossesParallelogram(pWorld, towardsLight, rampCorner, rampAlong, rampUp, margin);
    maybe |= rayCrossesParallelogram(pWorld, towardsLight, rampCorner, rampAlong, rampUp, -margin);
  }
  return surely ? Analytic::Shadowed : maybe ? Analytic::Ambiguous : Analytic::Lit;
}

}  // namespace sl::test
