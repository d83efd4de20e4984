// Helpers for technique tests: render a small frame, and an exact CPU
// shadow-ray test to judge visibility against.
#pragma once

#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "pipeline/default_scene.h"
#include "pipeline/scene_defaults.h"
#include "techniques/technique.h"

namespace sl::test {

inline FrameRequest smallRequest(const Scene& scene, int width = 96, int height = 64) {
  FrameRequest request;
  request.scene = &scene;
  request.camera = scene.cameras.front();
  request.lights = scene.lights;
  request.width = width;
  request.height = height;
  return request;
}

// Renders technique `name` with one worker and with three (other tiles):
// the same visibility and the same color bytes.
inline void expectSameForAnyThreadCount(const Scene& scene, std::string_view name,
                                        const std::vector<std::string>& sets = {}) {
  const Technique* technique = findTechnique(name);
  ASSERT_NE(technique, nullptr) << name;
  const FrameRequest request = smallRequest(scene, 120, 80);
  RenderContext one({1, 64}), three({3, 16});
  const Frame a = technique->render(one, request, technique->parse(sets));
  const Frame b = technique->render(three, request, technique->parse(sets));
  EXPECT_EQ(a.visibility, b.visibility) << name;
  EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4))) << name;
}

// Moller-Trumbore, in double: distance along the ray, if it hits (t > 0).
inline std::optional<double> rayTriangle(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& a,
                                         const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(dir, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-18) return std::nullopt;
  const glm::dvec3 s = origin - a;
  const double u = glm::dot(s, p) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(dir, q) / det;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = glm::dot(e2, q) / det;
  if (t <= 0) return std::nullopt;
  return t;
}

// Whether the segment from p towards the light is blocked by any triangle of
// any mesh except `skipMesh`. Brute force: fine for the default scene.
inline bool occluded(const Scene& scene, const glm::vec3& p, const Light& light, int skipMesh) {
  glm::dvec3 dir;
  double maxT;
  if (light.type == Light::Type::Directional) {
    dir = -glm::dvec3(light.direction);
    maxT = 1e30;
  } else {
    dir = glm::dvec3(light.position) - glm::dvec3(p);
    maxT = 1.0;
  }
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (int(m) == skipMesh) continue;
    const MeshInstance& mesh = scene.meshes[m];
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
      const auto hit = rayTriangle(p, dir, mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                                   mesh.positions[mesh.indices[3 * t + 2]]);
      if (hit && *hit < maxT) return true;
    }
  }
  return false;
}

}  // namespace sl::test
