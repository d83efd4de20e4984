#include "techniques/shadow_map.h"

#include <cmath>
#include <optional>
#include <string>

#include "pipeline/blended_pass.h"
#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "techniques/light_depth_map.h"
#include "techniques/unshadowed.h"

namespace sl {

std::vector<TechniqueParameter> ShadowMapTechnique::parameters() const {
  return {
      {"size", "2048", "texels", "shadow map side"},
      {"constant_bias", "0.02", "world units", "the receiver moves this far towards the light before the test"},
      {"slope_bias", "1.5", "GL polygon offset factor", "slope-scaled bias of the light pass"},
      {"offset_units", "2", "depth-resolution steps", "GL polygon offset units of the light pass"},
      {"normal_offset", "0", "texels", "the receiver moves this many map texels along its normal"},
      {"receiver_plane", "0", "0 or 1",
       "1: receiver-plane depth bias, the receiver's depth extrapolated along its plane to the texel centre"},
      {"plane_epsilon", "0.0001", "window depth (the map's [0, 1])",
       "receiver_plane=1 only: the extrapolated depth moves this much towards the light"},
      {"fit", "scene", "scene or camera",
       "light frustum: the whole scene, or (directional lights) what the camera sees of it"},
  };
}

namespace {

struct MapTest {
  bool receiverPlane = false;
  float planeEpsilon = 0.0f;
};

MapTest mapTestParameters(const ParameterSet& parameters) {
  MapTest test;
  const float receiverPlane = parameters.number("receiver_plane");
  if (receiverPlane != 0.0f && receiverPlane != 1.0f) throw InputError("shadow-map: receiver_plane must be 0 or 1");
  test.receiverPlane = receiverPlane == 1.0f;
  test.planeEpsilon = parameters.number("plane_epsilon");
  if (!(test.planeEpsilon >= 0.0f)) throw InputError("shadow-map: plane_epsilon must be >= 0");
  return test;
}

// The `fit` parameter: true for "camera".
bool fitsCamera(const ParameterSet& parameters) {
  const std::string fit = parameters.text("fit");
  if (fit != "scene" && fit != "camera") throw InputError("shadow-map: fit must be 'scene' or 'camera', not '" + fit + "'");
  return fit == "camera";
}

LightView fittedView(bool fitCamera, const FrameRequest& request, const Light& light, int size) {
  if (!fitCamera) return fitLightView(*request.scene, light, size);
  const float aspect = float(request.width) / float(request.height);
  return fitLightViewToCamera(*request.scene, light, request.camera, aspect, size);
}

// The receiver's depth compared with texel (tx, ty): its own, or with the
// receiver-plane bias its plane's depth at the texel centre, less epsilon.
float comparedDepth(const MapTest& test, const LightDepthMap& map, const MapPoint& point, const glm::vec3& pWorld,
                    const glm::vec3& normal, int tx, int ty) {
  if (!test.receiverPlane) return point.depth;
  const std::optional<glm::vec2> gradient = receiverPlaneDepthGradient(map.view, map.size, pWorld, normal);
  if (!gradient) return point.depth - test.planeEpsilon;  // edge-on to the light: no plane to follow
  const glm::vec2 toCentre(float(tx) + 0.5f - point.x, float(ty) + 0.5f - point.y);
  return point.depth + glm::dot(*gradient, toCentre) - test.planeEpsilon;
}

}  // namespace

void ShadowMapTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                                Frame& frame) const {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const int size = mapSizeParameter(parameters, name());
  const float constantBias = parameters.number("constant_bias");
  const float normalOffset = parameters.number("normal_offset");
  const MapTest test = mapTestParameters(parameters);
  const bool fitCamera = fitsCamera(parameters);
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);

  // Pass 2 first: the camera's G-buffer, the points to test.
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);
  const size_t lightCount = request.lights.size();
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (request.recordShadowCasters) frame.shadowCaster.assign(pixels * lightCount, -1);

  // Pass 1, per light, then the test for every covered pixel. Every face
  // casts (no culling), as every surface stops the truth's shadow rays.
  raster::RenderState lightState;
  lightState.depth.testEnabled = true;
  lightState.polygonOffset = {true, parameters.number("slope_bias"), parameters.number("offset_units")};
  LightDepthMap map;
  for (size_t l = 0; l < lightCount; ++l) {
    const Light& light = request.lights[l];
    renderLightDepthMap(context, items, fittedView(fitCamera, request, light, size), size, lightState,
                        request.recordShadowCasters, map);
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        const glm::vec3 normal(frame.normal[p]);
        const glm::vec3 receiver =
            biasedReceiver(light, map.view, glm::vec3(frame.position[p]), normal, constantBias, normalOffset);
        const std::optional<MapPoint> point = toMap(map.view, size, receiver);
        if (!point) continue;  // outside the light's frustum: lit
        // Nearest texel.
        const int tx = std::min(int(point->x), size - 1), ty = std::min(int(point->y), size - 1);
        const bool lit = comparedDepth(test, map, *point, receiver, normal, tx, ty) <= map.depthAt(tx, ty);
        frame.visibility[p * lightCount + l] = lit ? 1.0f : 0.0f;
        if (!lit && request.recordShadowCasters) frame.shadowCaster[p * lightCount + l] = map.casterAt(tx, ty);
      }
    });
  }
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawBlendedSurfaces(context, items, cameraClipFromWorld(request), request.camera.eye, request.lights, gbuffer,
                      frame);
}

}  // namespace sl
