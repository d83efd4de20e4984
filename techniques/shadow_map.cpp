#include "techniques/shadow_map.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/blended_pass.h"
#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "techniques/unshadowed.h"

namespace sl {

std::vector<TechniqueParameter> ShadowMapTechnique::parameters() const {
  return {
      {"size", "2048", "texels", "shadow map side"},
      {"constant_bias", "0.02", "world units", "the receiver moves this far towards the light before the test"},
      {"slope_bias", "1.5", "GL polygon offset factor", "slope-scaled bias of the light pass"},
      {"offset_units", "2", "depth-resolution steps", "GL polygon offset units of the light pass"},
      {"normal_offset", "0", "texels", "the receiver moves this many map texels along its normal"},
  };
}

namespace {

glm::vec3 anyPerpendicular(const glm::vec3& v) {
  return std::abs(v.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
}

}  // namespace

LightView fitLightView(const Scene& scene, const Light& light, int mapSize) {
  const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
  const float radius = std::max(0.5f * glm::length(scene.boundsMax - scene.boundsMin), 1e-4f);
  LightView view;
  if (light.type == Light::Type::Directional) {
    // Compute the light's view: looking along its direction at the centre,
    // from outside the bounding sphere; an orthographic box holding it.
    const glm::vec3 eye = centre - light.direction * (2.0f * radius);
    const glm::mat4 viewFromWorld = glm::lookAtRH(eye, centre, anyPerpendicular(light.direction));
    const glm::mat4 clipFromView = glm::orthoRH_NO(-radius, radius, -radius, radius, radius * 0.5f, radius * 3.5f);
    view.clipFromWorld = clipFromView * viewFromWorld;
    view.texelWorldSize = 2.0f * radius / float(mapSize);
    return view;
  }
  // Point and spot lights: a perspective frustum from the light towards the
  // centre (spot: along its axis, as wide as its cone).
  const float distance = glm::length(centre - light.position);
  glm::vec3 axis = light.type == Light::Type::Spot ? light.direction
                                                   : (distance > 0.0f ? (centre - light.position) / distance
                                                                      : glm::vec3(0, -1, 0));
  float halfAngle = light.type == Light::Type::Spot ? light.outerConeAngle
                                                    : (distance > radius ? std::asin(radius / distance) : 1.45f);
  halfAngle = std::clamp(halfAngle, 0.01f, 1.45f);  // below 83 degrees: a perspective map needs a finite frustum
  const float nearPlane = std::max(distance - radius, radius * 1e-3f);
  const float farPlane = distance + radius;
  const glm::mat4 viewFromWorld = glm::lookAtRH(light.position, light.position + axis, anyPerpendicular(axis));
  const glm::mat4 clipFromView = glm::perspectiveRH_NO(2.0f * halfAngle, 1.0f, nearPlane, farPlane);
  view.clipFromWorld = clipFromView * viewFromWorld;
  view.texelWorldSize = 2.0f * distance * std::tan(halfAngle) / float(mapSize);
  return view;
}

void ShadowMapTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                                Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const float sizeValue = parameters.number("size");
  if (!(sizeValue >= 16 && sizeValue <= raster::kMaxFramebufferSide) || sizeValue != std::floor(sizeValue)) {
    throw InputError("shadow-map: size must be a whole number of texels in [16, 16384]");
  }
  const int size = int(sizeValue);
  const float constantBias = parameters.number("constant_bias");
  const float normalOffset = parameters.number("normal_offset");
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);

  // Pass 2 first: the camera's G-buffer, the points to test.
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);
  raster::Framebuffer& gbuffer = context.framebuffers.get("gbuffer", gbufferDesc(request.width, request.height));
  drawGBuffer(rasterizer, gbuffer, items, clipFromWorld, request.camera.eye);
  frameFromGBuffer(rasterizer, gbuffer, int(request.lights.size()), frame);

  // Pass 1, per light, then the test for every covered pixel.
  raster::RenderState lightState;
  lightState.depth.testEnabled = true;
  lightState.polygonOffset = {true, parameters.number("slope_bias"), parameters.number("offset_units")};
  raster::Framebuffer& map = context.framebuffers.get("shadow-map", {size, size, 0, true, false});
  const size_t lightCount = request.lights.size();
  for (size_t l = 0; l < lightCount; ++l) {
    const Light& light = request.lights[l];
    const LightView view = fitLightView(scene, light, size);
    rasterizer.clear(map, {});
    drawDepthOnly(rasterizer, map, items, view.clipFromWorld, lightState);

    const std::vector<float>& depth = map.depth();
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        // The receiver, moved by the normal offset and the constant bias.
        glm::vec3 pWorld(frame.position[p]);
        pWorld += glm::vec3(frame.normal[p]) * (normalOffset * view.texelWorldSize);
        pWorld += directionToLight(light, pWorld) * constantBias;
        // Into the map: window coordinates of the light pass (row 0 at the top).
        const glm::vec4 pLightClip = view.clipFromWorld * glm::vec4(pWorld, 1.0f);
        if (!(pLightClip.w > 0.0f)) continue;  // behind a point light's frustum: lit
        const glm::vec3 ndc = glm::vec3(pLightClip) / pLightClip.w;
        if (std::abs(ndc.x) > 1.0f || std::abs(ndc.y) > 1.0f || ndc.z > 1.0f) continue;  // outside the map: lit
        const int tx = std::min(int((ndc.x * 0.5f + 0.5f) * float(size)), size - 1);
        const int ty = std::min(int((0.5f - ndc.y * 0.5f) * float(size)), size - 1);
        const float receiverDepth = ndc.z * 0.5f + 0.5f;
        const bool lit = receiverDepth <= depth[size_t(ty) * size_t(size) + size_t(tx)];
        frame.visibility[p * lightCount + l] = lit ? 1.0f : 0.0f;
      }
    });
  }
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, clipFromWorld, request.camera.eye, request.lights, gbuffer, frame);
}

}  // namespace sl
