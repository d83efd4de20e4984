#include "techniques/planar_shadow.h"

#include <cmath>

#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "techniques/unshadowed.h"

namespace sl {

using raster::CompareFunc;
using raster::StencilOp;

std::vector<TechniqueParameter> PlanarShadowTechnique::parameters() const {
  return {
      {"plane", "", "node name", "the receiver: a planar mesh; default the lowest large horizontal one, else a floor"},
      {"offset_factor", "-1", "GL polygon offset factor", "slope-scaled offset of the projected occluders"},
      {"offset_units", "-4", "GL polygon offset units", "constant offset of the projected occluders"},
  };
}

std::optional<glm::vec4> planeOfMesh(const MeshInstance& mesh) {
  // Normal: area-weighted sum of face normals (follows the front faces).
  glm::dvec3 sum(0.0);
  for (size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::dvec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
                     c = mesh.positions[mesh.indices[3 * t + 2]];
    sum += glm::cross(b - a, c - a);
  }
  if (glm::length(sum) == 0.0) return std::nullopt;
  const glm::dvec3 n = glm::normalize(sum);
  const double d = -glm::dot(n, glm::dvec3(mesh.positions[mesh.indices[0]]));
  const double tolerance = 1e-4 * glm::length(glm::dvec3(mesh.boundsMax - mesh.boundsMin));
  for (const uint32_t i : mesh.indices) {
    if (std::abs(glm::dot(n, glm::dvec3(mesh.positions[i])) + d) > tolerance) return std::nullopt;
  }
  return glm::vec4(glm::vec3(n), float(d));
}

glm::mat4 planarProjection(const glm::vec4& plane, const glm::vec4& light) {
  // M = (P . L) I - L P^T: M x lies on the plane, on the line through x and L.
  const float pDotL = glm::dot(plane, light);
  glm::mat4 m(0.0f);
  for (int column = 0; column < 4; ++column)
    for (int row = 0; row < 4; ++row) m[column][row] = (row == column ? pDotL : 0.0f) - light[row] * plane[column];
  return m;
}

namespace {

// The receiver chosen for this frame: a mesh of the scene and its plane.
struct Receiver {
  int32_t meshId = -1;
  glm::vec4 plane{0, 1, 0, 0};
};

// A large floor quad under the scene, facing up.
MeshInstance makeFloor(const Scene& scene) {
  const glm::vec3 center = 0.5f * (scene.boundsMin + scene.boundsMax);
  const glm::vec3 extent = scene.boundsMax - scene.boundsMin;
  const float half = 1.5f * std::max({extent.x, extent.z, 1e-3f});
  const float y = scene.boundsMin.y;
  MeshInstance floor;
  floor.name = "planar_shadow_floor";
  floor.positions = {{center.x - half, y, center.z - half}, {center.x - half, y, center.z + half},
                     {center.x + half, y, center.z + half}, {center.x + half, y, center.z - half}};
  floor.normals.assign(4, glm::vec3(0, 1, 0));
  floor.indices = {0, 1, 2, 0, 2, 3};
  floor.updateBounds();
  return floor;
}

Material floorMaterial() {
  Material material;
  material.name = "planar_shadow_floor";
  material.baseColorFactor = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  material.doubleSided = true;
  return material;
}

bool findFloor(const Scene& scene, Receiver& receiver);

// The named receiver, else the scene's floor (prepareScene adds one to a
// scene that has none).
Receiver chooseReceiver(const Scene& scene, const ParameterSet& parameters) {
  Receiver receiver;
  const std::string named = parameters.text("plane");
  if (!named.empty()) {
    const MeshInstance* mesh = scene.findMesh(named);
    if (!mesh) throw InputError("planar-shadow: no node named '" + named + "'");
    const auto plane = planeOfMesh(*mesh);
    if (!plane) throw InputError("planar-shadow: node '" + named + "' is not planar");
    receiver.meshId = int32_t(mesh - scene.meshes.data());
    receiver.plane = *plane;
    return receiver;
  }
  if (!findFloor(scene, receiver)) {
    throw InputError("planar-shadow: the scene has no floor to receive shadows (name one with --set plane=NODE)");
  }
  return receiver;
}

}  // namespace

void PlanarShadowTechnique::prepareScene(Scene& scene, const ParameterSet& parameters) const {
  Receiver receiver;
  if (!parameters.text("plane").empty() || findFloor(scene, receiver)) return;
  MeshInstance floor = makeFloor(scene);
  floor.materialIndex = int(scene.materials.size());
  scene.materials.push_back(floorMaterial());
  scene.meshes.push_back(std::move(floor));
  scene.updateBounds();
  scene.log.push_back("planar-shadow: no floor in the scene: added 'planar_shadow_floor' under it");
}

namespace {

// The lowest planar, upward-facing mesh that spans at least a quarter of
// the scene's horizontal extent is the floor the scene already has.
bool findFloor(const Scene& scene, Receiver& receiver) {
  const glm::vec3 extent = scene.boundsMax - scene.boundsMin;
  const float diagonal = glm::length(extent);
  float bestArea = 0.0f;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const MeshInstance& mesh = scene.meshes[i];
    const glm::vec3 size = mesh.boundsMax - mesh.boundsMin;
    const float area = size.x * size.z;
    if (mesh.boundsMax.y > scene.boundsMin.y + 1e-3f * diagonal || area < 0.25f * extent.x * extent.z) continue;
    const auto plane = planeOfMesh(mesh);
    if (!plane || plane->y < 0.99f || area <= bestArea) continue;
    bestArea = area;
    receiver.meshId = int32_t(i);
    receiver.plane = *plane;
  }
  return receiver.meshId >= 0;
}

constexpr uint8_t kReceiverMark = 1, kShadowMark = 2;

}  // namespace

void PlanarShadowTechnique::render(RenderContext& context, const FrameRequest& request,
                                   const ParameterSet& parameters, Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const Scene& scene = *request.scene;
  const Receiver receiver = chooseReceiver(scene, parameters);
  const std::vector<DrawItem> items = makeDrawList(scene);
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);

  // Pass 1: G-buffer, with the receiver marking the stencil where it is visible.
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  drawGBuffer(rasterizer, gbuffer, items, clipFromWorld, request.camera.eye,
              [&](const DrawItem& item, raster::RenderState& state) {
                state.stencil.enabled = true;
                state.stencil.front.ref = item.meshId == receiver.meshId ? kReceiverMark : 0;
                state.stencil.front.depthPass = StencilOp::Replace;
                state.stencil.back = state.stencil.front;
              },
              request.clipPlane);
  frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), frame);

  // Pass 2, per light: projected occluders into the stencil.
  raster::RenderState shadowState;
  shadowState.depth.testEnabled = true;
  shadowState.depth.func = CompareFunc::LessEqual;
  shadowState.depth.writeMask = false;
  shadowState.polygonOffset = {true, parameters.number("offset_factor"), parameters.number("offset_units")};
  shadowState.stencil.enabled = true;
  shadowState.stencil.front.func = CompareFunc::Equal;
  shadowState.stencil.front.ref = kReceiverMark;
  shadowState.stencil.front.depthPass = StencilOp::Incr;
  shadowState.stencil.back = shadowState.stencil.front;  // the projection may flip winding
  shadowState.colorMask = {false, false, false, false};
  auto& stencil = gbuffer.stencil();
  const size_t lightCount = request.lights.size();
  for (size_t l = 0; l < lightCount; ++l) {
    const Light& light = request.lights[l];
    const bool directional = light.type == Light::Type::Directional;
    const glm::vec4 lightHomogeneous = directional ? glm::vec4(-light.direction, 0.0f) : glm::vec4(light.position, 1.0f);
    // Orient the plane so the light is on its positive side.
    glm::vec4 plane = receiver.plane;
    if (glm::dot(plane, lightHomogeneous) < 0.0f) plane = -plane;
    const float lightHeight = glm::dot(plane, lightHomogeneous);
    if (!(lightHeight > 0.0f)) continue;  // light in the plane: no shadow to project
    const glm::mat4 clipFromProjected = clipFromWorld * planarProjection(plane, lightHomogeneous);
    raster::RenderState state = shadowState;
    // Clip distance 0: above the plane; 1 (point lights): below the light.
    state.clipDistanceEnabled = directional ? 0x1 : 0x3;
    for (const DrawItem& item : items) {
      if (item.meshId == receiver.meshId) continue;
      const MeshInstance& mesh = *item.mesh;
      raster::DrawCall call;
      call.state = state;
      const MeshInstance::PositionStream stream = mesh.positionStream();
      call.vertexCount = uint32_t(stream.positions.size());
      call.indices = stream.indices;
      call.vertexShader = [positions = stream.positions, clipFromProjected, plane,
                           lightHeight](uint32_t i, raster::VertexOut& out) {
        const glm::vec4 pWorld(positions[i], 1.0f);
        out.clip = clipFromProjected * pWorld;
        const float height = glm::dot(plane, pWorld);
        out.clipDistance[0] = height;
        out.clipDistance[1] = lightHeight - height;
      };
      rasterizer.draw(gbuffer, std::move(call));
    }
    rasterizer.finish();

    // Pass 3: visibility from the stencil; keep the requested light's
    // stencil as the frame's, then reset the shadow marks for the next light.
    if (int(l) == request.stencilLight) frame.stencil = stencil;
    for (size_t p = 0; p < stencil.size(); ++p) {
      if (stencil[p] == kShadowMark) {
        frame.visibility[p * lightCount + l] = 0.0f;
        stencil[p] = kReceiverMark;
      }
    }
  }
  if (size_t(request.stencilLight) >= lightCount) frame.stencil = stencil;
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawCameraBlendedSurfaces(context, request, items, gbuffer, frame);
}

}  // namespace sl
