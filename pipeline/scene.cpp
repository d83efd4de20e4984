#include "pipeline/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace sl {

// ---- Texture ---------------------------------------------------------------

namespace {

// REPEAT wrapping (glTF 2.0 §3.8.4.3): only the fractional part is used.
// Computed in double and before any integer conversion, so huge or
// non-finite coordinates cannot overflow an int.
double wrapRepeat(float t) {
  if (!std::isfinite(t)) return 0.0;
  const double f = double(t) - std::floor(double(t));
  return f < 1.0 ? f : 0.0;  // f can round up to 1.0 for tiny negative t
}

int wrapIndex(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

glm::vec4 Texture::sample(glm::vec2 uv) const {
  if (width <= 0 || height <= 0 || texelsLinear.empty()) return glm::vec4(1.0f);

  // Texel (i, j) covers [i, i+1) x [j, j+1) with its centre at +0.5; find the
  // four centres around the sample point.
  const double x = wrapRepeat(uv.x) * width - 0.5;
  const double y = wrapRepeat(uv.y) * height - 0.5;
  const double x0 = std::floor(x);
  const double y0 = std::floor(y);
  const float fx = float(x - x0);
  const float fy = float(y - y0);
  const int i0 = wrapIndex(int(x0), width), i1 = wrapIndex(int(x0) + 1, width);
  const int j0 = wrapIndex(int(y0), height), j1 = wrapIndex(int(y0) + 1, height);

  // Blend horizontally, then vertically.
  const glm::vec4 top = glm::mix(texel(i0, j0), texel(i1, j0), fx);
  const glm::vec4 bottom = glm::mix(texel(i0, j1), texel(i1, j1), fx);
  return glm::mix(top, bottom, fy);
}

// ---- MeshInstance ----------------------------------------------------------

void MeshInstance::updateBounds() {
  // Over the vertices triangles use: unreferenced vertices do not draw.
  glm::vec3 lo(std::numeric_limits<float>::infinity());
  glm::vec3 hi(-std::numeric_limits<float>::infinity());
  for (uint32_t index : indices) {
    lo = glm::min(lo, positions[index]);
    hi = glm::max(hi, positions[index]);
  }
  if (indices.empty()) lo = hi = glm::vec3(0.0f);
  boundsMin = lo;
  boundsMax = hi;
}

// ---- Camera ----------------------------------------------------------------

glm::mat4 Camera::viewFromWorld() const { return glm::lookAtRH(eye, target, up); }

glm::mat4 Camera::clipFromView(float aspect) const {
  const float fovY = glm::radians(fovYDegrees);
  if (std::isinf(farPlane)) return glm::infinitePerspectiveRH(fovY, aspect, nearPlane);
  return glm::perspectiveRH_NO(fovY, aspect, nearPlane, farPlane);
}

// ---- Scene -----------------------------------------------------------------

size_t Scene::triangleCount() const {
  size_t count = 0;
  for (const MeshInstance& mesh : meshes) count += mesh.triangleCount();
  return count;
}

const MeshInstance* Scene::findMesh(std::string_view name) const {
  auto it = std::find_if(meshes.begin(), meshes.end(), [&](const MeshInstance& m) { return m.name == name; });
  return it == meshes.end() ? nullptr : &*it;
}

const Material& Scene::materialOf(const MeshInstance& mesh) const {
  static const Material kDefaultMaterial{.name = "default"};
  if (mesh.materialIndex < 0 || size_t(mesh.materialIndex) >= materials.size()) return kDefaultMaterial;
  return materials[size_t(mesh.materialIndex)];
}

void Scene::updateBounds() {
  glm::vec3 lo(std::numeric_limits<float>::infinity());
  glm::vec3 hi(-std::numeric_limits<float>::infinity());
  for (MeshInstance& mesh : meshes) {
    mesh.updateBounds();
    if (mesh.indices.empty()) continue;
    lo = glm::min(lo, mesh.boundsMin);
    hi = glm::max(hi, mesh.boundsMax);
  }
  if (lo.x > hi.x) lo = hi = glm::vec3(0.0f);
  boundsMin = lo;
  boundsMax = hi;
}

}  // namespace sl
