#include "pipeline/passes.h"

#include <cmath>

namespace sl {

using raster::DrawCall;
using raster::FragmentIn;
using raster::FragmentOut;
using raster::VertexOut;

namespace {

std::vector<glm::vec3> computeFaceNormals(const MeshInstance& mesh) {
  std::vector<glm::vec3> normals(mesh.triangleCount());
  for (size_t t = 0; t < normals.size(); ++t) {
    const glm::vec3& a = mesh.positions[mesh.indices[3 * t]];
    const glm::vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
    const glm::vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);
    const float length = glm::length(n);
    normals[t] = length > 0.0f && std::isfinite(length) ? n / length : glm::vec3(0, 1, 0);
  }
  return normals;
}

constexpr int kVaryingPosition = kSurfaceVaryingPosition, kVaryingNormal = kSurfaceVaryingNormal,
              kVaryingUv = kSurfaceVaryingUv;

}  // namespace

raster::VertexShader surfaceVertexShader(const MeshInstance& mesh, const glm::mat4& clipFromWorld,
                                         const ClipPlane& clipPlane) {
  const bool hasUv = !mesh.texcoords.empty();
  return [&mesh, clipFromWorld, clipPlane, hasUv](uint32_t i, VertexOut& out) {
    const glm::vec3& p = mesh.positions[i];
    out.clip = clipFromWorld * glm::vec4(p, 1.0f);
    out.clipDistance[0] = glm::dot(clipPlane, glm::vec4(p, 1.0f));
    const glm::vec3& n = mesh.normals[i];
    const glm::vec2 uv = hasUv ? mesh.texcoords[i] : glm::vec2(0.0f);
    const float v[kSurfaceVaryingCount] = {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y};
    std::copy(v, v + kSurfaceVaryingCount, out.varyings.begin());
  };
}

void enableClipPlane(const ClipPlane& clipPlane, raster::RenderState& state) {
  if (clipPlaneEnabled(clipPlane)) state.clipDistanceEnabled |= 1u;
}

DrawItem makeDrawItem(const MeshInstance& mesh, const Material& material, int32_t meshId) {
  DrawItem item;
  item.mesh = &mesh;
  item.material = &material;
  item.meshId = meshId;
  item.faceNormals = computeFaceNormals(mesh);
  return item;
}

std::vector<DrawItem> makeDrawList(const Scene& scene) {
  std::vector<DrawItem> items;
  items.reserve(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const MeshInstance& mesh = scene.meshes[i];
    DrawItem item = makeDrawItem(mesh, scene.materialOf(mesh), int32_t(i));
    const int texture = item.material->baseColorTexture;
    if (texture >= 0 && size_t(texture) < scene.textures.size() && !mesh.texcoords.empty()) {
      item.baseColorTexture = &scene.textures[size_t(texture)];
    }
    items.push_back(std::move(item));
  }
  return items;
}

raster::RenderState opaqueSurfaceState(const Material& material) {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.depth.func = raster::CompareFunc::Less;
  state.cull.enabled = !material.doubleSided;
  state.cull.face = raster::CullFace::Back;
  return state;
}

raster::FramebufferDesc gbufferDesc(int width, int height) {
  return {width, height, kGBufferTargetCount, true, true};
}

void drawGBuffer(raster::Rasterizer& rasterizer, raster::Framebuffer& gbuffer, std::span<const DrawItem> items,
                 const glm::mat4& clipFromWorld, const glm::vec3& eyeWorld, const StateAdjuster& adjust,
                 const ClipPlane& clipPlane) {
  rasterizer.queueClear(gbuffer, {});
  drawSurfaces(rasterizer, gbuffer, items, clipFromWorld, eyeWorld, adjust, clipPlane);
}

void drawSurfaces(raster::Rasterizer& rasterizer, raster::Framebuffer& gbuffer, std::span<const DrawItem> items,
                  const glm::mat4& clipFromWorld, const glm::vec3& eyeWorld, const StateAdjuster& adjust,
                  const ClipPlane& clipPlane) {
  for (const DrawItem& item : items) {
    if (item.material->alphaMode == Material::AlphaMode::Blend) continue;
    const MeshInstance& mesh = *item.mesh;
    DrawCall call;
    call.state = opaqueSurfaceState(*item.material);
    enableClipPlane(clipPlane, call.state);
    if (adjust) adjust(item, call.state);
    call.vertexCount = uint32_t(mesh.positions.size());
    call.indices = mesh.indices;
    call.varyingCount = kSurfaceVaryingCount;
    call.vertexShader = surfaceVertexShader(mesh, clipFromWorld, clipPlane);
    const Material& material = *item.material;
    const Texture* texture = item.baseColorTexture;
    const bool masked = material.alphaMode == Material::AlphaMode::Mask;
    call.shaderMayDiscard = masked;
    call.fragmentShader = [&item, &material, texture, masked, eyeWorld](const FragmentIn& in, FragmentOut& out) {
      const float* v = in.varyings;
      glm::vec4 albedo = material.baseColorFactor;
      if (texture) albedo *= texture->sample({v[kVaryingUv], v[kVaryingUv + 1]});
      if (masked && albedo.a < material.alphaCutoff) return false;
      const glm::vec3 pWorld(v[kVaryingPosition], v[kVaryingPosition + 1], v[kVaryingPosition + 2]);
      glm::vec3 face = item.faceNormals[in.primitiveId];
      if (glm::dot(face, eyeWorld - pWorld) < 0.0f) face = -face;
      glm::vec3 shading(v[kVaryingNormal], v[kVaryingNormal + 1], v[kVaryingNormal + 2]);
      const float length = glm::length(shading);
      shading = length > 0.0f ? shading / length : face;
      // Double-sided back faces are lit with the reversed normal (glTF 2.0 §3.9.5).
      if (!in.frontFacing) shading = -shading;
      out.color[kGBufferAlbedo] = glm::vec4(glm::vec3(albedo), 1.0f);
      out.color[kGBufferPosition] = glm::vec4(pWorld, 1.0f);
      out.color[kGBufferNormal] = glm::vec4(face, float(item.meshId));
      out.color[kGBufferShading] = glm::vec4(shading, float(in.primitiveId));
      return true;
    };
    rasterizer.draw(gbuffer, std::move(call));
  }
  rasterizer.finish();
}

void drawDepthOnly(raster::Rasterizer& rasterizer, raster::Framebuffer& target, std::span<const DrawItem> items,
                   const glm::mat4& clipFromWorld, const raster::RenderState& state) {
  for (const DrawItem& item : items) {
    const MeshInstance& mesh = *item.mesh;
    DrawCall call;
    call.state = state;
    if (!state.cull.enabled) {
      call.state.cull.enabled = !item.material->doubleSided;
      call.state.cull.face = raster::CullFace::Back;
    }
    const MeshInstance::PositionStream stream = mesh.positionStream();
    call.vertexCount = uint32_t(stream.positions.size());
    call.indices = stream.indices;
    call.vertexShader = [positions = stream.positions, clipFromWorld](uint32_t i, VertexOut& out) {
      out.clip = clipFromWorld * glm::vec4(positions[i], 1.0f);
    };
    rasterizer.draw(target, std::move(call));
  }
  rasterizer.finish();
}

void frameFromGBuffer(raster::Rasterizer& rasterizer, const raster::Framebuffer& gbuffer, int lightCount, Frame& frame) {
  frame.width = gbuffer.width();
  frame.height = gbuffer.height();
  frame.lightCount = lightCount;
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  // Sized here, filled row by row on the workers below: copied on one
  // thread, these planes were the serial part of a camera pass.
  frame.color.resize(pixels);
  frame.depth.resize(pixels);
  frame.stencil.resize(pixels);
  frame.stencilFill.clear();  // a technique with stencil passes fills it
  frame.visibility.resize(pixels * size_t(lightCount));
  frame.shadowCaster.clear();  // a technique that knows its casters fills it
  frame.reflection.clear();    // so do the reflection techniques
  frame.mirrorMeshes.clear();
  frame.reflectionDepth = 0;
  frame.mirrorOpacity = 0.0f;
  frame.position.resize(pixels);
  frame.normal.resize(pixels);
  frame.meshId.resize(pixels);
  frame.primitiveId.resize(pixels);
  const auto& position = gbuffer.color(kGBufferPosition);
  const auto& normal = gbuffer.color(kGBufferNormal);
  const auto& shading = gbuffer.color(kGBufferShading);
  const int width = frame.width;
  const size_t lights = size_t(lightCount);
  rasterizer.parallelFor(frame.height, [&](int y) {
    const size_t rowBegin = size_t(y) * size_t(width), rowEnd = rowBegin + size_t(width);
    std::copy(gbuffer.depth().begin() + long(rowBegin), gbuffer.depth().begin() + long(rowEnd),
              frame.depth.begin() + long(rowBegin));
    std::fill(frame.stencil.begin() + long(rowBegin), frame.stencil.begin() + long(rowEnd), uint8_t(0));
    std::fill(frame.visibility.begin() + long(rowBegin * lights), frame.visibility.begin() + long(rowEnd * lights),
              1.0f);
    for (size_t p = rowBegin; p < rowEnd; ++p) {
      const bool covered = position[p].w > 0.0f;
      frame.position[p] = position[p];
      frame.normal[p] = glm::vec4(glm::vec3(normal[p]), covered ? 1.0f : 0.0f);
      frame.meshId[p] = covered ? int32_t(normal[p].w) : -1;
      frame.primitiveId[p] = covered ? int32_t(shading[p].w) : -1;
    }
  });
}

glm::vec3 directionToLight(const Light& light, const glm::vec3& pWorld) {
  if (light.type == Light::Type::Directional) return -light.direction;
  const glm::vec3 d = light.position - pWorld;
  const float length = glm::length(d);
  return length > 0.0f ? d / length : glm::vec3(0, 1, 0);
}

float spotFactor(const Light& light, const glm::vec3& pWorld) {
  if (light.type == Light::Type::Directional) return 1.0f;
  const glm::vec3 d = pWorld - light.position;
  if (glm::length(d) > light.range) return 0.0f;
  if (light.type == Light::Type::Point) return 1.0f;
  // KHR_lights_punctual's smooth falloff between the inner and outer cone.
  const float cosOuter = std::cos(light.outerConeAngle), cosInner = std::cos(light.innerConeAngle);
  const float cd = glm::dot(glm::normalize(d), light.direction);
  const float t = (cd - cosOuter) / std::max(cosInner - cosOuter, 1e-4f);
  return std::clamp(t, 0.0f, 1.0f);
}

void shadeLambert(raster::Rasterizer& rasterizer, const raster::Framebuffer& gbuffer, std::span<const Light> lights,
                  Frame& frame, const ShadingOptions& options) {
  const auto& albedo = gbuffer.color(kGBufferAlbedo);
  const auto& position = gbuffer.color(kGBufferPosition);
  const auto& shading = gbuffer.color(kGBufferShading);
  const size_t lightCount = lights.size();
  const int width = frame.width;
  rasterizer.parallelFor(frame.height, [&](int y) {
  for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
    if (position[p].w <= 0.0f) {
      frame.color[p] = options.background;
      continue;
    }
    const float irradiance = lambertIrradiance(lights, glm::vec3(position[p]), glm::vec3(shading[p]),
                                               frame.visibility.data() + p * lightCount, options.ambient);
    frame.color[p] = glm::vec4(glm::vec3(albedo[p]) * irradiance, 1.0f);
  }
  });
}

float lambertIrradiance(std::span<const Light> lights, const glm::vec3& pWorld, const glm::vec3& normal,
                        const float* visibility, float ambient) {
  const float weight = lights.empty() ? 0.0f : (1.0f - ambient) / float(lights.size());
  float irradiance = ambient;
  for (size_t l = 0; l < lights.size(); ++l) {
    const float nDotL = std::max(0.0f, glm::dot(normal, directionToLight(lights[l], pWorld)));
    irradiance += weight * (visibility ? visibility[l] : 1.0f) * nDotL * spotFactor(lights[l], pWorld);
  }
  return irradiance;
}

}  // namespace sl
