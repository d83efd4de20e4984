#include "pipeline/scene_defaults.h"

#include <algorithm>
#include <cmath>

namespace sl {

namespace {

struct BoundingSphere {
  glm::vec3 center;
  float radius;
};

// The sphere around the bounds box; a point or empty scene gets radius 1 so
// the camera still has somewhere to stand.
BoundingSphere boundingSphere(const Scene& scene) {
  const glm::vec3 center = 0.5f * (scene.boundsMin + scene.boundsMax);
  const float radius = 0.5f * glm::length(scene.boundsMax - scene.boundsMin);
  return {center, radius > 0.0f && std::isfinite(radius) ? radius : 1.0f};
}

Camera framingCamera(const BoundingSphere& sphere) {
  // A sphere of radius r fits a vertical fov when seen from r / sin(fov / 2).
  const float halfFov = 0.5f * glm::radians(kDefaultFovYDegrees);
  const float distance = sphere.radius / std::sin(halfFov);
  const glm::vec3 fromCenter = glm::normalize(glm::vec3(0.6f, 0.5f, 1.0f));  // right, up, front

  Camera camera;
  camera.eye = sphere.center + distance * fromCenter;
  camera.target = sphere.center;
  camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
  camera.fovYDegrees = kDefaultFovYDegrees;
  // Planes 2 r either side of the eye's distance: loose around the sphere,
  // and near stays positive (distance - 2 r is about 0.6 r at 45 degrees).
  camera.nearPlane = std::max(sphere.radius * 0.01f, distance - 2.0f * sphere.radius);
  camera.farPlane = distance + 2.0f * sphere.radius;
  camera.source = "default";
  return camera;
}

Light defaultSun(const BoundingSphere& sphere) {
  Light sun;
  sun.type = Light::Type::Directional;
  sun.name = "sun";
  sun.direction = glm::normalize(kDefaultSunDirection);
  sun.position = sphere.center - 2.0f * sphere.radius * sun.direction;  // informative only
  return sun;
}

// Above the scene at 1.5 times the bounds height; a flat scene (a ground
// plane alone) uses the radius instead, so the light is not in the plane.
Light defaultPointLight(const Scene& scene, const BoundingSphere& sphere) {
  float height = scene.boundsMax.y - scene.boundsMin.y;
  if (!(height >= 0.1f * sphere.radius)) height = sphere.radius;
  Light point;
  point.type = Light::Type::Point;
  point.name = "default point light";
  point.position = glm::vec3(sphere.center.x, scene.boundsMin.y + 1.5f * height, sphere.center.z);
  return point;
}

}  // namespace

void addDefaultViewAndLights(Scene& scene) {
  const BoundingSphere sphere = boundingSphere(scene);
  if (scene.cameras.empty()) {
    scene.cameras.push_back(framingCamera(sphere));
    scene.log.push_back("no camera in scene: framed the bounds with a default camera");
  }
  if (scene.lights.empty()) {
    scene.lights.push_back(defaultSun(sphere));
    scene.lights.push_back(defaultPointLight(scene, sphere));
    scene.log.push_back("no light in scene: placed default sun and point light");
  }
}

}  // namespace sl
