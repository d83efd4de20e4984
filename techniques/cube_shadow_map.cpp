#include "techniques/cube_shadow_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/errors.h"

namespace sl {

namespace {

// Six faces of size^2 texels each (plus as many caster ids): beyond this a
// cube costs gigabytes.
constexpr int kMaxCubeFaceSide = 4096;

// OpenGL 4.5 Table 8.19, one row per face in GL order: sc, tc and ma as
// picks of r = (rx, ry, rz), ma signed so that it is |ma| on its own face.
struct FaceAxes {
  glm::vec3 sc, tc, ma;
};
const std::array<FaceAxes, kCubeFaceCount> kFaceAxes = {{
    {{0, 0, -1}, {0, -1, 0}, {1, 0, 0}},   // +X: sc = -rz, tc = -ry, ma = rx
    {{0, 0, 1}, {0, -1, 0}, {-1, 0, 0}},   // -X: sc = +rz, tc = -ry, ma = rx
    {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},     // +Y: sc = +rx, tc = +rz, ma = ry
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},   // -Y: sc = +rx, tc = -rz, ma = ry
    {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}},    // +Z: sc = +rx, tc = -ry, ma = rz
    {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},  // -Z: sc = -rx, tc = -ry, ma = rz
}};

// The faces' near and far planes for a light (see the header).
struct CubeDepthRange {
  float nearPlane = 0.0f, farPlane = 0.0f;
};
CubeDepthRange cubeDepthRange(const Scene& scene, const glm::vec3& lightWorld) {
  const float radius = std::max(0.5f * glm::length(scene.boundsMax - scene.boundsMin), 1e-4f);
  const glm::vec3 nearestInBox = glm::clamp(lightWorld, scene.boundsMin, scene.boundsMax);
  const glm::vec3 toFarthestCorner =
      glm::max(glm::abs(lightWorld - scene.boundsMin), glm::abs(lightWorld - scene.boundsMax));
  CubeDepthRange range;
  // |ma| >= |r| / sqrt(3) > |r| / 2: nothing in the box is nearer than that.
  range.nearPlane = std::max(0.5f * glm::length(nearestInBox - lightWorld), 1e-3f * radius);
  // |ma| <= |r|: nothing in the box is farther.
  range.farPlane = std::max(1.01f * glm::length(toFarthestCorner), 2.0f * range.nearPlane);
  return range;
}

}  // namespace

CubeCoordinates cubeCoordinates(const glm::vec3& r) {
  // Major axis: the largest magnitude; ties (GL leaves them to the
  // implementation, deterministic in r) go to x, then y.
  const glm::vec3 a = glm::abs(r);
  CubeCoordinates at;
  if (a.x >= a.y && a.x >= a.z) {
    at.face = r.x >= 0.0f ? CubeFace::PositiveX : CubeFace::NegativeX;
  } else if (a.y >= a.z) {
    at.face = r.y >= 0.0f ? CubeFace::PositiveY : CubeFace::NegativeY;
  } else {
    at.face = r.z >= 0.0f ? CubeFace::PositiveZ : CubeFace::NegativeZ;
  }
  const FaceAxes& axes = kFaceAxes[size_t(at.face)];
  at.majorAxis = glm::dot(axes.ma, r);
  if (!(at.majorAxis > 0.0f)) return {};
  // |sc| <= |ma| exactly, so s and t stay in [0, 1].
  at.s = 0.5f * (glm::dot(axes.sc, r) / at.majorAxis + 1.0f);
  at.t = 0.5f * (glm::dot(axes.tc, r) / at.majorAxis + 1.0f);
  return at;
}

LightView cubeFaceView(const glm::vec3& lightWorld, CubeFace face, float nearPlane, float farPlane, int size) {
  // GL's perspective depth of the distance |ma| along the face's axis.
  const float a = (farPlane + nearPlane) / (farPlane - nearPlane);
  const float b = -2.0f * farPlane * nearPlane / (farPlane - nearPlane);
  const FaceAxes& axes = kFaceAxes[size_t(face)];
  // Rows (sc, tc, a * ma, ma) of r = p - light; glm is column-major.
  glm::mat4 clipFromLight(0.0f);
  for (int c = 0; c < 3; ++c) {
    clipFromLight[c][0] = axes.sc[c];
    clipFromLight[c][1] = axes.tc[c];
    clipFromLight[c][2] = a * axes.ma[c];
    clipFromLight[c][3] = axes.ma[c];
  }
  clipFromLight[3][2] = b;
  LightView view;
  view.clipFromWorld = clipFromLight * glm::translate(glm::mat4(1.0f), -lightWorld);
  view.texelWorldSize = 2.0f / float(size);
  return view;
}

void renderCubeDepthMap(RenderContext& context, std::span<const DrawItem> items, const Scene& scene,
                        const Light& light, int size, const raster::RenderState& state, bool recordCasters,
                        CubeDepthMap& cube) {
  const CubeDepthRange range = cubeDepthRange(scene, light.position);
  cube.lightWorld = light.position;
  for (int f = 0; f < kCubeFaceCount; ++f) {
    const LightView view = cubeFaceView(light.position, CubeFace(f), range.nearPlane, range.farPlane, size);
    renderLightDepthMap(context, items, view, size, state, recordCasters, cube.faces[size_t(f)]);
  }
}

ShadowSample cubeShadowTest(const CubeDepthMap& cube, const Light& light, const glm::vec3& pWorld,
                            const glm::vec3& normal, const DepthBias& bias) {
  // The biases, the normal offset in texels of the face at the point's
  // major-axis distance.
  const CubeCoordinates unmoved = cubeCoordinates(pWorld - cube.lightWorld);
  if (!(unmoved.majorAxis > 0.0f)) return {};  // at the light itself: lit
  LightView atPoint = cube.faces[size_t(unmoved.face)].view;
  atPoint.texelWorldSize *= unmoved.majorAxis;
  const glm::vec3 receiver =
      biasedReceiver(light, atPoint, pWorld, normal, bias.constantWorld, bias.normalOffsetTexels);

  // GL's face and texel for the moved point; its depth as the face's pass
  // computes it.
  const CubeCoordinates at = cubeCoordinates(receiver - cube.lightWorld);
  if (!(at.majorAxis > 0.0f)) return {};
  const LightDepthMap& map = cube.faces[size_t(at.face)];
  const glm::vec4 clip = map.view.clipFromWorld * glm::vec4(receiver, 1.0f);
  MapPoint point;
  point.x = at.s * float(map.size);
  point.y = (1.0f - at.t) * float(map.size);  // row 0 at the top holds t = 1
  point.depth = 0.5f * clip.z / clip.w + 0.5f;
  if (!(point.depth <= 1.0f)) return {};  // beyond the far plane: lit, as toMap has it
  return compareNearest(map, point);
}

std::vector<TechniqueParameter> CubeShadowMapTechnique::parameters() const {
  std::vector<TechniqueParameter> all = {{"size", "1024", "texels", "side of each cube face (and of a 2D map)"}};
  for (TechniqueParameter& p : depthBiasParameters()) all.push_back(std::move(p));
  return all;
}

void CubeShadowMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                    const ParameterSet& parameters, Frame& frame) const {
  const int size = mapSizeParameter(parameters, name());
  if (size > kMaxCubeFaceSide) {
    throw InputError("cube-shadow-map: size must be at most " + std::to_string(kMaxCubeFaceSide) +
                     " texels (six faces of size x size)");
  }
  const DepthBias bias = depthBiasFrom(parameters);
  const Scene& scene = *request.scene;
  const std::vector<DrawItem> items = makeDrawList(scene);
  CubeDepthMap& cube = context.scratch<CubeDepthMap>("cube-shadow-map");
  LightDepthMap& map = context.scratch<LightDepthMap>("cube-shadow-map/2d");
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) -> ReceiverTest {
        if (light.type != Light::Type::Point) {
          // Directional and spot lights: shadow-map's one 2D map.
          return lightDepthMapTest(context, items, scene, light, size, bias, request.recordShadowCasters,
                                   compareNearest, map);
        }
        renderCubeDepthMap(context, items, scene, light, size, lightPassState(bias), request.recordShadowCasters,
                           cube);
        return [&](const glm::vec3& pWorld, const glm::vec3& normal) {
          return cubeShadowTest(cube, light, pWorld, normal, bias);
        };
      },
      frame);
}

}  // namespace sl
