#include "pipeline/blended_pass.h"

#include <algorithm>
#include <numeric>

namespace sl {

namespace {
constexpr int kVaryingPosition = kSurfaceVaryingPosition, kVaryingNormal = kSurfaceVaryingNormal,
              kVaryingUv = kSurfaceVaryingUv;
}

void drawBlendedSurfaces(RenderContext& context, std::span<const DrawItem> items, const glm::mat4& clipFromWorld,
                         const glm::vec3& eyeWorld, std::span<const Light> lights, const raster::Framebuffer& gbuffer,
                         Frame& frame, const ClipPlane& clipPlane, const ShadingOptions& options) {
  // Back to front, ties in submission order (stable sort: deterministic).
  std::vector<const DrawItem*> blended;
  for (const DrawItem& item : items)
    if (item.material->alphaMode == Material::AlphaMode::Blend) blended.push_back(&item);
  if (blended.empty()) return;
  auto distance = [&](const DrawItem* item) {
    return glm::distance(0.5f * (item->mesh->boundsMin + item->mesh->boundsMax), eyeWorld);
  };
  std::stable_sort(blended.begin(), blended.end(),
                   [&](const DrawItem* a, const DrawItem* b) { return distance(a) > distance(b); });

  // The shaded frame and the G-buffer depth become the target's planes.
  raster::Framebuffer& target =
      context.framebuffers.get("blended", {frame.width, frame.height, 1, true, false});
  std::copy(frame.color.begin(), frame.color.end(), target.color(0).begin());
  std::copy(gbuffer.depth().begin(), gbuffer.depth().end(), target.depth().begin());

  for (const DrawItem* item : blended) {
    const MeshInstance& mesh = *item->mesh;
    const Material& material = *item->material;
    raster::DrawCall call;
    call.state = opaqueSurfaceState(material);
    call.state.depth.writeMask = false;
    call.state.blend = raster::BlendState::alpha();
    enableClipPlane(clipPlane, call.state);
    call.vertexCount = uint32_t(mesh.positions.size());
    call.indices = mesh.indices;
    call.varyingCount = kSurfaceVaryingCount;
    call.vertexShader = surfaceVertexShader(mesh, clipFromWorld, clipPlane);
    const Texture* texture = item->baseColorTexture;
    call.fragmentShader = [&material, texture, lights, options](const raster::FragmentIn& in, raster::FragmentOut& out) {
      const float* v = in.varyings;
      glm::vec4 albedo = material.baseColorFactor;
      if (texture) albedo *= texture->sample({v[kVaryingUv], v[kVaryingUv + 1]});
      glm::vec3 n(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
      const float length = glm::length(n);
      n = length > 0.0f ? n / length : glm::vec3(0, 1, 0);
      if (!in.frontFacing) n = -n;
      const glm::vec3 pWorld(v[kVaryingPosition], v[kVaryingPosition + 1], v[kVaryingPosition + 2]);
      const float irradiance = lambertIrradiance(lights, pWorld, n, nullptr, options.ambient);
      out.color[0] = glm::vec4(glm::vec3(albedo) * irradiance, albedo.a);
      return true;
    };
    context.rasterizer.draw(target, std::move(call));
  }
  context.rasterizer.finish();
  std::copy(target.color(0).begin(), target.color(0).end(), frame.color.begin());
}

}  // namespace sl
