// Scenes with known answers for the ground-truth tests, built in code, and
// hand-made frames that place surface points exactly where a test wants them.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "pipeline/frame.h"
#include "pipeline/scene.h"

namespace sl::test {

// Where the truth tests allow slack, and why (one place, see STYLE.md).
struct TruthTolerances {
  // Floor pixels whose back-projected point lies closer than this to the
  // occluder's edge (world units, in the occluder's plane) are not judged:
  // float positions from the G-buffer cannot say on which side they are.
  static constexpr double kAnalyticEdge = 1e-3;
  // Relative error of the occluder distance: float ray/triangle arithmetic.
  static constexpr double kBlockerDistanceRelative = 1e-4;
  // Primary rays on the default scene: pixel centres on a silhouette or a
  // shared edge may be given to the other triangle by Embree's float test
  // than by the rasterizer's fixed-point fill rule. At most this fraction of
  // the covered pixels.
  static constexpr double kPrimaryMismatchFraction = 1e-3;
};

// A horizontal quad at height y over [x0, x1] x [z0, z1], two triangles
// split along the (x0, z0)-(x1, z1) diagonal, CCW seen from above when
// facingUp (normal +Y), else from below.
inline MeshInstance horizontalQuad(const char* name, float y, float x0, float x1, float z0, float z1,
                                   bool facingUp = true) {
  MeshInstance quad;
  quad.name = name;
  quad.positions = {{x0, y, z0}, {x0, y, z1}, {x1, y, z1}, {x1, y, z0}};
  quad.normals.assign(4, glm::vec3(0, facingUp ? 1.0f : -1.0f, 0));
  quad.indices = facingUp ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3} : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
  quad.updateBounds();
  return quad;
}

// A closed axis-aligned box, outward normals, CCW seen from outside.
inline MeshInstance closedBox(const char* name, const glm::vec3& centre, const glm::vec3& half) {
  MeshInstance box;
  box.name = name;
  // For each face: an outward axis and two tangents whose cross is it.
  const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& n : axes) {
    const glm::vec3 t = glm::abs(n.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 s = glm::cross(t, n);  // s x t = n
    const uint32_t base = uint32_t(box.positions.size());
    for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      box.positions.push_back(centre + half * (n + c.x * s + c.y * t));
      box.normals.push_back(n);
    }
    for (const uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) box.indices.push_back(base + i);
  }
  box.updateBounds();
  return box;
}

inline Light pointLight(const glm::vec3& position) {
  Light light;
  light.type = Light::Type::Point;
  light.position = position;
  return light;
}

inline Light directionalLight(const glm::vec3& direction) {
  Light light;
  light.type = Light::Type::Directional;
  light.direction = glm::normalize(direction);
  return light;
}

// One surface point of a hand-made frame.
struct SurfacePoint {
  glm::vec3 pWorld;
  glm::vec3 normal;
  int32_t mesh = 0, primitive = 0;
};

// A 1-row frame with the given points as its covered pixels.
inline Frame frameOfPoints(const std::vector<SurfacePoint>& points, int lightCount) {
  Frame frame;
  frame.width = int(points.size());
  frame.height = 1;
  frame.lightCount = lightCount;
  for (const SurfacePoint& point : points) {
    frame.position.push_back(glm::vec4(point.pWorld, 1.0f));
    frame.normal.push_back(glm::vec4(point.normal, 1.0f));
    frame.meshId.push_back(point.mesh);
    frame.primitiveId.push_back(point.primitive);
  }
  frame.depth.assign(points.size(), 0.5f);
  frame.visibility.assign(points.size() * size_t(lightCount), 1.0f);
  return frame;
}

// The triangle of horizontalQuad(x0, x1, z0, z1, facingUp) holding (x, z).
inline int32_t quadTriangle(float x, float z, float x0, float x1, float z0, float z1) {
  const float u = (x - x0) / (x1 - x0), v = (z - z0) / (z1 - z0);
  return v > u ? 0 : 1;
}

}  // namespace sl::test
