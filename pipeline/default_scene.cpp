#include "pipeline/default_scene.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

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

// ---- Shadow-volume scenes ----------------------------------------------------------

namespace {

// The sun both volume scenes share the set-up of: a directional light along
// `direction`, placed far up its ray for the techniques that need a position.
Light sunAlong(glm::vec3 direction) {
  Light sun;
  sun.type = Light::Type::Directional;
  sun.name = "sun";
  sun.direction = glm::normalize(direction);
  sun.position = -20.0f * sun.direction;
  return sun;
}

Camera cameraAt(glm::vec3 eye, glm::vec3 target, float fovYDegrees) {
  Camera camera;
  camera.eye = eye;
  camera.target = target;
  camera.fovYDegrees = fovYDegrees;
  camera.nearPlane = 0.1f;
  camera.farPlane = 100.0f;
  camera.source = "default";
  return camera;
}

}  // namespace

Scene makeOpenMeshScene() {
  Scene scene;
  enum : int { kGround, kRed, kBlue, kYellow };
  scene.materials = {material("ground", {0.7f, 0.7f, 0.7f}), material("red", {0.8f, 0.2f, 0.1f}),
                     material("blue", {0.2f, 0.4f, 0.9f}), material("yellow", {0.9f, 0.8f, 0.2f}, true)};
  MeshInstance ground = namedMesh("ground", kGround);
  addFace(ground, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 40.0f, 40.0f);
  // Single-sided, facing down, away from the sun: it casts, but has no
  // light-facing triangle for a silhouette volume to start from.
  MeshInstance unlit = namedMesh("unlit_quad", kRed);
  addFace(unlit, {-2.0f, 1.5f, 0.0f}, {0.0f, -1.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, 1.0f, 1.0f);
  // Three fins on the edge (1, 1.5, 0)-(4, 1.5, 0), tilted -50, 0 and 50
  // degrees about it, each running the edge in the same direction: an edge
  // of three light-facing triangles (non-manifold). Each fin has its own
  // vertices (and normal); the edge's are equal bit for bit.
  MeshInstance fan = namedMesh("fan", kBlue);
  for (const float degrees : {-50.0f, 0.0f, 50.0f}) {
    const float radians = glm::radians(degrees);
    const uint32_t first = uint32_t(fan.positions.size());
    fan.positions.insert(fan.positions.end(), {{1.0f, 1.5f, 0.0f},
                                               {4.0f, 1.5f, 0.0f},
                                               {1.0f, 1.5f + std::sin(radians), -std::cos(radians)}});
    fan.normals.insert(fan.normals.end(), 3, glm::vec3(0.0f, std::cos(radians), std::sin(radians)));
    fan.indices.insert(fan.indices.end(), {first, first + 1, first + 2});
  }
  MeshInstance openBox = namedMesh("open_box", kYellow);
  addBoxFaces(openBox, {2.5f, 0.5f, 2.5f}, {0.6f, 0.5f, 0.6f}, false);
  scene.meshes = {ground, unlit, fan, openBox};
  scene.cameras = {cameraAt({0.0f, 9.0f, 7.0f}, {0.0f, 0.0f, -0.5f}, 45.0f)};
  scene.lights = {sunAlong({0.3f, -1.0f, 0.2f})};
  scene.updateBounds();
  scene.log.push_back("built-in scene open-meshes");
  return scene;
}

Scene makeNestedVolumesScene() {
  Scene scene;
  enum : int { kGround, kRed, kGreen, kOrange, kBlue };
  scene.materials = {material("ground", {0.6f, 0.6f, 0.6f}), material("red", {0.8f, 0.15f, 0.1f}),
                     material("green", {0.2f, 0.7f, 0.2f}), material("orange", {0.9f, 0.5f, 0.1f}),
                     material("blue", {0.15f, 0.3f, 0.85f})};
  MeshInstance ground = namedMesh("ground", kGround);
  addFace(ground, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 15.0f, 15.0f);
  // Two canopies over the eye (1.6 m up at the origin): the ray from the
  // eye to the sun passes through both, so the eye is in two volumes.
  MeshInstance canopyLow = namedMesh("canopy_low", kOrange);
  addBoxFaces(canopyLow, {0.0f, 3.0f, -1.5f}, {2.0f, 0.2f, 3.0f}, true);
  MeshInstance canopyHigh = namedMesh("canopy_high", kBlue);
  addBoxFaces(canopyHigh, {0.5f, 5.0f, -1.0f}, {2.5f, 0.2f, 3.5f}, true);
  // Nested: the pillar stands inside the shadow of the slab above it.
  MeshInstance pillar = namedMesh("pillar", kGreen);
  addBoxFaces(pillar, {4.0f, 1.0f, -5.0f}, {0.5f, 1.0f, 0.5f}, true);
  MeshInstance slab = namedMesh("slab_over_pillar", kRed);
  addBoxFaces(slab, {4.0f, 4.0f, -5.0f}, {1.5f, 0.2f, 1.5f}, true);
  // Overlapping: two slabs whose shadows share part of their area.
  MeshInstance overlapLow = namedMesh("overlap_low", kOrange);
  addBoxFaces(overlapLow, {-4.0f, 1.5f, -5.0f}, {1.0f, 0.3f, 1.0f}, true);
  MeshInstance overlapHigh = namedMesh("overlap_high", kBlue);
  addBoxFaces(overlapHigh, {-3.0f, 3.0f, -4.4f}, {1.0f, 0.3f, 1.0f}, true);
  scene.meshes = {ground, canopyLow, canopyHigh, pillar, slab, overlapLow, overlapHigh};
  scene.cameras = {cameraAt({0.0f, 1.6f, 0.0f}, {0.0f, 0.2f, -6.0f}, 70.0f)};
  scene.lights = {sunAlong({0.15f, -1.0f, 0.1f})};
  scene.updateBounds();
  scene.log.push_back("built-in scene nested-volumes");
  return scene;
}

// ---- Mirror scene ----------------------------------------------------------------

Scene makeMirrorScene() {
  Scene scene = makeDefaultScene();
  Material mirror;
  mirror.name = "mirror";
  mirror.baseColorFactor = glm::vec4(0.9f, 0.9f, 0.95f, 1.0f);
  mirror.metallicFactor = 1.0f;  // glTF's perfect mirror (metallic 1, roughness 0)
  mirror.roughnessFactor = 0.0f;
  const int kMirror = int(scene.materials.size());
  scene.materials.push_back(mirror);
  const int kPurple = int(scene.materials.size());
  scene.materials.push_back(material("purple", {0.6f, 0.2f, 0.7f}));

  // A mirror tile lying just above the ground in front of the objects, and a
  // mirror wall behind them; each sees the other (a mirror in a mirror).
  MeshInstance floor = namedMesh("mirror_floor", kMirror);
  addFace(floor, {0.0f, 0.01f, 4.5f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 2.0f, 4.5f);
  MeshInstance wall = namedMesh("mirror_wall", kMirror);
  addFace(wall, {0.0f, 2.0f, -6.0f}, {0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}, 6.0f, 2.0f);
  // A box through the wall: only its front half may appear in the reflection.
  MeshInstance straddling = namedMesh("box_through_wall", kPurple);
  addBoxFaces(straddling, {5.2f, 0.75f, -6.0f}, {0.5f, 0.75f, 0.8f}, true);
  scene.meshes.push_back(floor);
  scene.meshes.push_back(wall);
  scene.meshes.push_back(straddling);
  scene.cameras = {cameraAt({1.0f, 4.0f, 13.0f}, {0.0f, 1.2f, 0.0f}, 50.0f)};
  scene.updateBounds();
  scene.log = {"built-in scene mirrors"};
  return scene;
}

Scene makeMirrorRoomScene() {
  Scene scene;
  enum : int { kRed, kGreen, kBlue, kYellow, kMagenta, kCyan, kGrey, kMirror };
  scene.materials = {material("red", {0.9f, 0.15f, 0.1f}),    material("green", {0.15f, 0.75f, 0.15f}),
                     material("blue", {0.15f, 0.25f, 0.9f}),   material("yellow", {0.85f, 0.8f, 0.15f}),
                     material("magenta", {0.8f, 0.15f, 0.8f}), material("cyan", {0.15f, 0.8f, 0.8f}),
                     material("grey", {0.7f, 0.7f, 0.7f})};
  Material mirror = material("mirror", {0.9f, 0.9f, 0.95f});
  mirror.metallicFactor = 1.0f;  // glTF's perfect mirror (metallic 1, roughness 0)
  mirror.roughnessFactor = 0.0f;
  scene.materials.push_back(mirror);

  // The six walls of the room x, z in [-5, 5], y in [0, 4], facing inwards.
  const glm::vec3 centre(0.0f, 2.0f, 0.0f);
  const float half[3] = {5.0f, 2.0f, 5.0f};
  const int colors[6] = {kRed, kGreen, kBlue, kYellow, kMagenta, kCyan};
  const char* names[6] = {"wall_east", "wall_west", "ceiling", "floor", "wall_south", "wall_north"};
  for (int wall = 0; wall < 6; ++wall) {
    const int axis = wall / 2;
    const float sign = wall % 2 == 0 ? 1.0f : -1.0f;
    glm::vec3 outward(0.0f), u(0.0f);
    outward[axis] = sign;
    u[(axis + 1) % 3] = 1.0f;
    MeshInstance mesh = namedMesh(names[wall], colors[wall]);
    addFace(mesh, centre + half[axis] * outward, -outward, u, half[(axis + 1) % 3], half[(axis + 2) % 3]);
    scene.meshes.push_back(mesh);
  }
  MeshInstance tile = namedMesh("mirror_floor", kMirror);
  addFace(tile, {0.0f, 0.01f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 3.0f, 3.0f);
  MeshInstance pillar = namedMesh("pillar", kGrey);
  addBoxFaces(pillar, {-2.5f, 1.0f, -3.5f}, {0.4f, 1.0f, 0.4f}, true);
  scene.meshes.push_back(tile);
  scene.meshes.push_back(pillar);
  scene.cameras = {cameraAt({0.5f, 2.6f, 4.5f}, {0.0f, 0.5f, -1.0f}, 60.0f)};
  Light lamp;
  lamp.type = Light::Type::Point;
  lamp.name = "lamp";
  lamp.position = {1.0f, 3.5f, 1.0f};
  scene.lights = {lamp};
  scene.updateBounds();
  scene.log = {"built-in scene mirror-room"};
  return scene;
}

// ---- Benchmark scene ----------------------------------------------------------------

namespace {

// A fixed 32-bit integer hash (a "lowbias32" xorshift-multiply mix), mapped
// to [0, 1): the box field's sizes and turns, the same on every platform.
float unitHash(uint32_t key) {
  key ^= key >> 16;
  key *= 0x7feb352du;
  key ^= key >> 15;
  key *= 0x846ca68bu;
  key ^= key >> 16;
  return float(key >> 8) * (1.0f / 16777216.0f);
}

// A closed box of 8 shared corners turned by `yawRadians` about +Y: 12
// triangles, counter-clockwise seen from outside. Each corner's normal points
// away from the box centre, so it leans out of all three faces it joins.
void addClosedBox(MeshInstance& mesh, glm::vec3 center, glm::vec3 half, float yawRadians) {
  const glm::vec3 xAxis(std::cos(yawRadians), 0.0f, -std::sin(yawRadians)), yAxis(0.0f, 1.0f, 0.0f),
      zAxis(std::sin(yawRadians), 0.0f, std::cos(yawRadians));
  const uint32_t first = uint32_t(mesh.positions.size());
  // Corner c has bit 0 for +x, bit 1 for +y, bit 2 for +z.
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 sign(c & 1 ? 1.0f : -1.0f, c & 2 ? 1.0f : -1.0f, c & 4 ? 1.0f : -1.0f);
    const glm::vec3 offset = sign.x * half.x * xAxis + sign.y * half.y * yAxis + sign.z * half.z * zAxis;
    mesh.positions.push_back(center + offset);
    mesh.normals.push_back(glm::normalize(offset));
  }
  // Each face's corners counter-clockwise seen from outside (the box frame
  // is right-handed, as the world's).
  const uint32_t faces[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
  for (const auto& f : faces) {
    mesh.indices.insert(mesh.indices.end(), {first + f[0], first + f[1], first + f[2], first + f[0], first + f[2],
                                             first + f[3]});
  }
}

}  // namespace

Scene makeBoxFieldScene() { return makeBoxFieldScene(144, 145); }  // 20,880 boxes

Scene makeBoxFieldScene(int columns, int rows) {
  Scene scene;
  enum : int { kGround, kWarm, kCool };
  scene.materials = {material("ground", {0.6f, 0.6f, 0.6f}), material("warm", {0.85f, 0.45f, 0.2f}),
                     material("cool", {0.25f, 0.45f, 0.8f})};
  constexpr float kPitch = 1.0f;  // metres between box centres
  const float x0 = -0.5f * kPitch * float(columns - 1), z0 = -0.5f * kPitch * float(rows - 1);

  // The ground: a closed slab 0.2 m thick whose top is y = 0.
  MeshInstance ground = namedMesh("ground", kGround);
  addClosedBox(ground, {0.0f, -0.1f, 0.0f}, {0.5f * kPitch * float(columns + 2), 0.1f, 0.5f * kPitch * float(rows + 2)},
               0.0f);
  scene.meshes.push_back(std::move(ground));

  // One mesh per row of boxes; every box's size and turn from its cell's hash.
  for (int row = 0; row < rows; ++row) {
    MeshInstance mesh = namedMesh("boxes_row" + std::to_string(row), row % 2 == 0 ? kWarm : kCool);
    for (int column = 0; column < columns; ++column) {
      const uint32_t cell = uint32_t(row * columns + column) * 4u;
      const glm::vec3 half(0.15f + 0.25f * unitHash(cell), 0.15f + 1.1f * unitHash(cell + 1),
                           0.15f + 0.25f * unitHash(cell + 2));
      const float yaw = glm::radians(30.0f) * (unitHash(cell + 3) - 0.5f);
      addClosedBox(mesh, {x0 + kPitch * float(column), half.y, z0 + kPitch * float(row)}, half, yaw);
    }
    scene.meshes.push_back(std::move(mesh));
  }
  // The camera of the 144 x 145 field, moved back as far as a larger field
  // is larger, so that it sees as much of it.
  const float scale = std::max(1.0f, float(std::max(columns, rows)) / 145.0f);
  scene.cameras = {cameraAt({0.0f, 45.0f * scale, 95.0f * scale}, {0.0f, 0.0f, 5.0f}, 50.0f)};
  scene.cameras[0].farPlane = 400.0f * scale;
  scene.lights = {sunAlong({-0.5f, -1.0f, -0.35f})};
  scene.updateBounds();
  scene.log = {"built-in scene boxes"};
  return scene;
}

std::vector<std::string> builtinSceneNames() {
  return {"default", "open-meshes", "nested-volumes", "mirrors", "mirror-room", "boxes"};
}

std::optional<Scene> makeBuiltinScene(std::string_view name) {
  if (name == "default") return makeDefaultScene();
  if (name == "open-meshes") return makeOpenMeshScene();
  if (name == "nested-volumes") return makeNestedVolumesScene();
  if (name == "mirrors") return makeMirrorScene();
  if (name == "mirror-room") return makeMirrorRoomScene();
  if (name == "boxes") return makeBoxFieldScene();
  if (name.starts_with("boxes:")) {
    // boxes:TRIANGLES, about that many: a near-square grid of boxes.
    const std::string_view count = name.substr(6);
    int64_t triangles = 0;
    const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), triangles);
    if (error != std::errc() || end != count.data() + count.size() || triangles < kMinBoxFieldTriangles ||
        triangles > kMaxBoxFieldTriangles) {
      return std::nullopt;
    }
    const int64_t boxes = std::max<int64_t>(1, (triangles - 12) / 12);  // the ground slab is a box too
    const int columns = std::max(1, int(std::lround(std::sqrt(double(boxes)))));
    const int rows = std::max(1, int(std::lround(double(boxes) / columns)));
    return makeBoxFieldScene(columns, rows);
  }
  return std::nullopt;
}

}  // namespace sl
