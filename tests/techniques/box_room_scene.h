// A closed box room for the environment-map tests: six inward-facing walls
// of six saturated colours (so a reflected color tells which wall it shows
// by its chromaticity), a white marker square on each wall off its centre
// in both of the wall's directions (so a cube map face flipped in s or t
// misses it), one point light at the room's centre, and optionally a
// mirror tile on the floor and a mirror sphere.
//
// Layout (world units, +Y up):
//   room      x and z in [-4, 4], y in [0, 4]; walls are meshes 0..5 in GL
//             cube face order of their outward axis: +X, -X, +Y (ceiling),
//             -Y (floor), +Z, -Z
//   markers   mesh 6: 0.5 x 0.5 squares on every wall, centred 1.5 from the
//             wall's centre along each of its two in-plane axes (+, +)
//   mirror    mesh 7 if any: the floor tile y = 0.01, x and z in [-3, 3]
//             ("mirror_floor"), or the sphere of radius 0.8 at the room's
//             centre (0, 2, 0) ("mirror_sphere"), smooth normals
//   light     point light at (0, 3, 0.5)
//   camera    (0, 2.5, 3.5) looking at (0, 0.5, -1), 60 degrees
#pragma once

#include <array>
#include <cmath>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include "pipeline/scene.h"
#include "square_occluder_scene.h"

namespace sl::test {

enum class RoomMirror { None, Floor, Sphere };

struct BoxRoom {
  static constexpr int kMarkers = 6, kMirror = 7;
  static constexpr std::array<glm::vec3, 6> kWallColors{{
      {0.9f, 0.1f, 0.1f},   // +X red
      {0.1f, 0.8f, 0.1f},   // -X green
      {0.1f, 0.2f, 0.9f},   // +Y ceiling blue
      {0.8f, 0.8f, 0.1f},   // -Y floor yellow
      {0.8f, 0.1f, 0.8f},   // +Z magenta
      {0.1f, 0.8f, 0.8f},   // -Z cyan
  }};
  static constexpr glm::vec3 kMarkerColor{1.0f, 1.0f, 1.0f};
  glm::vec3 boxMin{-4.0f, 0.0f, -4.0f}, boxMax{4.0f, 4.0f, 4.0f};
  glm::vec3 centre{0.0f, 2.0f, 0.0f};
  Scene scene;

  explicit BoxRoom(RoomMirror mirror) {
    for (const glm::vec3& color : kWallColors) scene.materials.push_back(plainMaterial(color));
    scene.materials.push_back(plainMaterial(kMarkerColor));
    Material mirrorMaterial = plainMaterial({0.9f, 0.9f, 0.9f});
    mirrorMaterial.metallicFactor = 1.0f;
    mirrorMaterial.roughnessFactor = 0.0f;
    scene.materials.push_back(mirrorMaterial);

    MeshInstance markers;
    markers.name = "markers";
    markers.materialIndex = kMarkers;
    for (int wall = 0; wall < 6; ++wall) {
      const int axis = wall / 2;
      const float sign = wall % 2 == 0 ? 1.0f : -1.0f;
      glm::vec3 outward(0.0f), u(0.0f), v(0.0f);
      outward[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      glm::vec3 wallCentre = centre + 2.0f * outward * (axis == 1 ? 1.0f : 2.0f);
      MeshInstance mesh;
      mesh.name = "wall" + std::to_string(wall);
      mesh.materialIndex = wall;
      const float halfU = axis == 0 ? 2.0f : 4.0f;  // u is y for the x walls
      const float halfV = axis == 2 ? 2.0f : 4.0f;  // v is y for the z walls
      addQuad(mesh, wallCentre, -outward, u, v, halfU, halfV);
      scene.meshes.push_back(mesh);
      // The marker just in front of the wall, off centre along u and v.
      addQuad(markers, wallCentre - 0.01f * outward + 1.5f * u + 1.5f * v, -outward, u, v, 0.25f, 0.25f);
    }
    scene.meshes.push_back(markers);

    if (mirror == RoomMirror::Floor) {
      MeshInstance tile;
      tile.name = "mirror_floor";
      tile.materialIndex = kMirror;
      addQuad(tile, {0.0f, 0.01f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 3.0f, 3.0f);
      scene.meshes.push_back(tile);
    } else if (mirror == RoomMirror::Sphere) {
      scene.meshes.push_back(sphere(centre, 0.8f, 32, 16));
    }

    Light light;
    light.type = Light::Type::Point;
    light.position = {0.0f, 3.0f, 0.5f};
    light.name = "room light";
    scene.lights = {light};
    Camera camera;
    camera.eye = {0.0f, 2.5f, 3.5f};
    camera.target = {0.0f, 0.5f, -1.0f};
    camera.fovYDegrees = 60.0f;
    camera.nearPlane = 0.05f;
    camera.farPlane = 100.0f;
    scene.cameras = {camera};
    scene.updateBounds();
  }

  // The wall whose color's chromaticity is nearest to this color's; 6 for
  // the white markers and the grey mirror.
  static int wallOfColor(const glm::vec3& color) {
    const float sum = color.r + color.g + color.b;
    if (!(sum > 0.0f)) return -1;
    const glm::vec3 chroma = color / sum;
    int best = 6;
    float bestDistance = glm::length(chroma - glm::vec3(1.0f / 3.0f));
    for (int wall = 0; wall < 6; ++wall) {
      const glm::vec3 c = kWallColors[size_t(wall)];
      const float d = glm::length(chroma - c / (c.r + c.g + c.b));
      if (d < bestDistance) {
        bestDistance = d;
        best = wall;
      }
    }
    return best;
  }

 private:
  static Material plainMaterial(const glm::vec3& color) {
    Material m;
    m.baseColorFactor = glm::vec4(color, 1.0f);
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 0.8f;
    return m;
  }

  // A rectangle facing `normal`, half sizes along u and v, flat normals.
  static void addQuad(MeshInstance& mesh, const glm::vec3& c, const glm::vec3& normal, const glm::vec3& u,
                      const glm::vec3& v, float halfU, float halfV) {
    square_occluder_detail::addQuad(mesh,
                                    {c - halfU * u - halfV * v, c + halfU * u - halfV * v, c + halfU * u + halfV * v,
                                     c - halfU * u + halfV * v},
                                    normal);
  }

  // UV sphere, outward counter-clockwise faces, smooth normals.
  static MeshInstance sphere(const glm::vec3& c, float radius, int segments, int rings) {
    MeshInstance mesh;
    mesh.name = "mirror_sphere";
    mesh.materialIndex = kMirror;
    for (int r = 0; r <= rings; ++r) {
      const float theta = glm::pi<float>() * float(r) / float(rings);
      for (int s = 0; s <= segments; ++s) {
        const float phi = glm::two_pi<float>() * float(s) / float(segments);
        const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
        mesh.positions.push_back(c + radius * n);
        mesh.normals.push_back(n);
      }
    }
    const auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r) {
      for (int s = 0; s < segments; ++s) {
        const uint32_t a = at(r, s), b = at(r, s + 1), cc = at(r + 1, s + 1), d = at(r + 1, s);
        // As the default scene's sphere; a pole row leaves out the triangle
        // that would have no area.
        if (r + 1 < rings) mesh.indices.insert(mesh.indices.end(), {a, d, cc});
        if (r > 0) mesh.indices.insert(mesh.indices.end(), {a, cc, b});
      }
    }
    return mesh;
  }
};

}  // namespace sl::test
