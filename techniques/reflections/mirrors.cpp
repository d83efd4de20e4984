#include "techniques/reflections/mirrors.h"

#include <algorithm>
#include <cmath>

#include "pipeline/errors.h"
#include "techniques/planar_shadow.h"

namespace sl {

bool isMirrorMaterial(const Material& material) {
  return material.metallicFactor == 1.0f && material.roughnessFactor == 0.0f;
}

namespace {

Mirror makeMirror(const Scene& scene, size_t meshIndex, bool requirePlanar, std::string_view technique) {
  const MeshInstance& mesh = scene.meshes[meshIndex];
  Mirror mirror;
  mirror.meshId = int32_t(meshIndex);
  mirror.doubleSided = scene.materialOf(mesh).doubleSided;
  const auto plane = mesh.triangleCount() > 0 ? planeOfMesh(mesh) : std::nullopt;
  if (plane) {
    const glm::vec3 n(*plane);
    const float length = glm::length(n);
    mirror.plane = *plane / length;
  } else if (requirePlanar) {
    throw InputError(std::string(technique) + ": mirror '" + mesh.name +
                     "' is not planar (a planar reflection needs one plane; environment-map takes curved mirrors)");
  }
  return mirror;
}

std::vector<std::string> splitNames(std::string_view named) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= named.size()) {
    const size_t comma = std::min(named.find(',', start), named.size());
    if (comma > start) names.emplace_back(named.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

}  // namespace

std::vector<Mirror> findMirrors(const Scene& scene, std::string_view named, bool requirePlanar,
                                std::string_view technique) {
  std::vector<Mirror> mirrors;
  if (!named.empty()) {
    for (const std::string& name : splitNames(named)) {
      bool found = false;
      for (size_t i = 0; i < scene.meshes.size(); ++i) {
        if (scene.meshes[i].name != name) continue;
        found = true;
        if (std::none_of(mirrors.begin(), mirrors.end(), [&](const Mirror& m) { return m.meshId == int32_t(i); }))
          mirrors.push_back(makeMirror(scene, i, requirePlanar, technique));
      }
      if (!found) throw InputError(std::string(technique) + ": no node named '" + name + "' to be a mirror");
    }
    std::sort(mirrors.begin(), mirrors.end(), [](const Mirror& a, const Mirror& b) { return a.meshId < b.meshId; });
    return mirrors;
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    if (isMirrorMaterial(scene.materialOf(scene.meshes[i])))
      mirrors.push_back(makeMirror(scene, i, requirePlanar, technique));
  }
  return mirrors;
}

std::vector<TechniqueParameter> mirrorParameters() {
  return {
      {"mirror", "", "node names",
       "the mirrors, separated by commas; default every primitive with metallic 1 and roughness 0"},
      {"mirror_opacity", "0.2", "fraction in [0, 1]",
       "how much of the mirror's own shading is drawn over its reflection"},
      {"mirror_floor", "", "world height",
       "adds a mirror floor 'mirror_floor_added' at this height over the scene (empty: none)"},
  };
}

void addMirrorFloor(Scene& scene, const ParameterSet& parameters, std::string_view technique) {
  if (parameters.text("mirror_floor").empty()) return;
  const float y = parameters.number("mirror_floor");
  if (!(y > scene.boundsMin.y && y < scene.boundsMax.y)) {
    throw InputError(std::string(technique) + ": mirror_floor " + parameters.text("mirror_floor") +
                     " is not inside the scene's height range");
  }
  Material material;
  material.name = "mirror_floor_added";
  material.baseColorFactor = glm::vec4(0.9f, 0.9f, 0.95f, 1.0f);
  material.metallicFactor = 1.0f;
  material.roughnessFactor = 0.0f;
  MeshInstance floor;
  floor.name = "mirror_floor_added";
  floor.materialIndex = int(scene.materials.size());
  const glm::vec3 lo = scene.boundsMin, hi = scene.boundsMax;
  floor.positions = {{lo.x, y, lo.z}, {lo.x, y, hi.z}, {hi.x, y, hi.z}, {hi.x, y, lo.z}};
  floor.normals.assign(4, glm::vec3(0, 1, 0));
  floor.indices = {0, 1, 2, 0, 2, 3};
  floor.updateBounds();
  scene.materials.push_back(material);
  scene.meshes.push_back(std::move(floor));
  scene.updateBounds();
  scene.log.push_back(std::string(technique) + ": added the mirror floor 'mirror_floor_added' at height " +
                      parameters.text("mirror_floor"));
}

float mirrorOpacityParameter(const ParameterSet& parameters, std::string_view technique) {
  const float opacity = parameters.number("mirror_opacity");
  if (opacity < 0.0f || opacity > 1.0f) {
    throw InputError(std::string(technique) + ": mirror_opacity must lie in [0, 1], not " +
                     parameters.text("mirror_opacity"));
  }
  return opacity;
}

const Technique& shadowTechniqueParameter(const ParameterSet& parameters, std::string_view technique) {
  const std::string name = parameters.text("shadows");
  const Technique* shadows = findTechnique(name);
  if (!shadows) throw InputError(std::string(technique) + ": shadows names no technique: '" + name + "'");
  if (shadows->drawsReflections()) {
    throw InputError(std::string(technique) + ": shadows must be a shadow technique, not '" + name + "'");
  }
  return *shadows;
}

glm::mat4 reflectionMatrix(const glm::vec4& plane) {
  // Columns of x -> x - 2 (n . x + d) n: I - 2 n n^T, translation -2 d n.
  const glm::vec3 n(plane);
  glm::mat4 m(1.0f);
  for (int column = 0; column < 3; ++column)
    for (int row = 0; row < 3; ++row) m[column][row] -= 2.0f * n[row] * n[column];
  m[3] = glm::vec4(-2.0f * plane.w * n, 1.0f);
  return m;
}

glm::vec3 reflectPoint(const glm::vec4& plane, const glm::vec3& point) {
  const glm::vec3 n(plane);
  return point - 2.0f * (glm::dot(n, point) + plane.w) * n;
}

glm::vec3 reflectDirection(const glm::vec4& plane, const glm::vec3& direction) {
  const glm::vec3 n(plane);
  return direction - 2.0f * glm::dot(n, direction) * n;
}

Camera reflectCamera(const Camera& camera, const glm::vec4& plane) {
  Camera reflected = camera;
  reflected.eye = reflectPoint(plane, camera.eye);
  reflected.target = reflectPoint(plane, camera.target);
  reflected.up = reflectDirection(plane, camera.up);
  return reflected;
}

Light reflectLight(const Light& light, const glm::vec4& plane) {
  Light reflected = light;
  reflected.position = reflectPoint(plane, light.position);
  reflected.direction = reflectDirection(plane, light.direction);
  return reflected;
}

glm::vec4 planeFacing(const glm::vec4& plane, const glm::vec3& eye) {
  return glm::dot(plane, glm::vec4(eye, 1.0f)) < 0.0f ? -plane : plane;
}

void composeMirrorPixels(raster::Rasterizer& rasterizer, float opacity, Frame& frame) {
  if (frame.reflection.empty()) return;
  const int width = frame.width;
  rasterizer.parallelFor(frame.height, [&](int y) {
    for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
      if (frame.reflection[p].w <= 0.0f) continue;
      const glm::vec3 mixed =
          (1.0f - opacity) * glm::vec3(frame.reflection[p]) + opacity * glm::vec3(frame.color[p]);
      frame.color[p] = glm::vec4(mixed, 1.0f);
    }
  });
}

}  // namespace sl
