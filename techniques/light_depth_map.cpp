#include "techniques/light_depth_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/errors.h"
#include "techniques/unshadowed.h"

namespace sl {

namespace {

glm::vec3 anyPerpendicular(const glm::vec3& v) {
  return std::abs(v.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
}

// A directional light's view space: looking along its direction at the
// scene's centre from outside the bounding sphere (eye 2 radii back).
glm::mat4 directionalViewFromWorld(const Light& light, const glm::vec3& centre, float radius) {
  const glm::vec3 eye = centre - light.direction * (2.0f * radius);
  return glm::lookAtRH(eye, centre, anyPerpendicular(light.direction));
}

// ---- Convex hexahedra (the view frustum, the scene's box) --------------------

// Corner i sits on the + side of its own x, y, z when bit 0, 1, 2 of i is set.
using Hexahedron = std::array<glm::vec3, 8>;

// inside: dot(normal, p) + offset >= 0.
struct Plane {
  glm::vec3 normal{0.0f};
  float offset = 0.0f;
  float distance(const glm::vec3& p) const { return glm::dot(normal, p) + offset; }
};

Hexahedron boxCorners(const glm::vec3& lo, const glm::vec3& hi) {
  Hexahedron corners;
  for (int i = 0; i < 8; ++i)
    corners[size_t(i)] = glm::vec3((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  return corners;
}

// The camera's frustum from depth nearDepth to farDepth (view space -z).
Hexahedron frustumCorners(const Camera& camera, float aspect, float nearDepth, float farDepth) {
  const glm::mat4 worldFromView = glm::inverse(camera.viewFromWorld());
  const float tanHalfFov = std::tan(0.5f * glm::radians(camera.fovYDegrees));
  Hexahedron corners;
  for (int i = 0; i < 8; ++i) {
    const float depth = (i & 4) ? farDepth : nearDepth;
    const glm::vec3 pView(((i & 1) ? 1.0f : -1.0f) * depth * tanHalfFov * aspect,
                          ((i & 2) ? 1.0f : -1.0f) * depth * tanHalfFov, -depth);
    corners[size_t(i)] = glm::vec3(worldFromView * glm::vec4(pView, 1.0f));
  }
  return corners;
}

// The six face planes, facing inwards (towards the corners' centroid).
std::array<Plane, 6> insidePlanes(const Hexahedron& corners) {
  glm::vec3 centroid(0.0f);
  for (const glm::vec3& c : corners) centroid += c / 8.0f;
  std::array<Plane, 6> planes;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // Three corners of the face where bit `axis` equals `side`.
      const int a = side << axis, b = a | (1 << ((axis + 1) % 3)), c = a | (1 << ((axis + 2) % 3));
      const glm::vec3 pa = corners[size_t(a)];
      glm::vec3 normal = glm::normalize(glm::cross(corners[size_t(b)] - pa, corners[size_t(c)] - pa));
      if (glm::dot(normal, centroid - pa) < 0.0f) normal = -normal;
      const int plane = 2 * axis + side;
      planes[size_t(plane)] = {normal, -glm::dot(normal, pa)};
    }
  }
  return planes;
}

// Appends the ends of the part of each edge of `solid` inside `clipper`
// (planes with `tolerance` world units of slack).
void addClippedEdges(const Hexahedron& solid, const std::array<Plane, 6>& clipper, float tolerance,
                     std::vector<glm::vec3>& points) {
  for (int i = 0; i < 8; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      if (i & (1 << axis)) continue;  // each edge once, from its - end
      const glm::vec3 p0 = solid[size_t(i)], p1 = solid[size_t(i | (1 << axis))];
      float t0 = 0.0f, t1 = 1.0f;
      for (const Plane& plane : clipper) {
        const float d0 = plane.distance(p0) + tolerance, d1 = plane.distance(p1) + tolerance;
        if (d0 < 0.0f && d1 < 0.0f) t1 = -1.0f;
        else if (d0 < 0.0f) t0 = std::max(t0, d0 / (d0 - d1));
        else if (d1 < 0.0f) t1 = std::min(t1, d0 / (d0 - d1));
      }
      if (t0 > t1) continue;
      points.push_back(p0 + t0 * (p1 - p0));
      points.push_back(p0 + t1 * (p1 - p0));
    }
  }
}

// The corners of the intersection of two convex hexahedra: every vertex of
// it is an end of a clipped edge of one of them (a corner inside the other,
// or where an edge of one crosses a face of the other).
std::vector<glm::vec3> intersectionCorners(const Hexahedron& a, const Hexahedron& b, float tolerance) {
  std::vector<glm::vec3> points;
  addClippedEdges(a, insidePlanes(b), tolerance, points);
  addClippedEdges(b, insidePlanes(a), tolerance, points);
  return points;
}

}  // namespace

LightView fitLightView(const Scene& scene, const Light& light, int mapSize) {
  const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
  const float radius = std::max(0.5f * glm::length(scene.boundsMax - scene.boundsMin), 1e-4f);
  LightView view;
  if (light.type == Light::Type::Directional) {
    // Looking along the light's direction at the centre, from outside the
    // bounding sphere; an orthographic box holding it.
    const glm::mat4 viewFromWorld = directionalViewFromWorld(light, centre, radius);
    const glm::mat4 clipFromView = glm::orthoRH_NO(-radius, radius, -radius, radius, radius * 0.5f, radius * 3.5f);
    view.clipFromWorld = clipFromView * viewFromWorld;
    view.texelWorldSize = 2.0f * radius / float(mapSize);
    return view;
  }
  // Point and spot lights: a perspective frustum from the light towards the
  // centre (spot: along its axis, as wide as its cone).
  const float distance = glm::length(centre - light.position);
  const glm::vec3 axis = light.type == Light::Type::Spot
                             ? light.direction
                             : (distance > 0.0f ? (centre - light.position) / distance : glm::vec3(0, -1, 0));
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

LightView fitLightViewToCamera(const Scene& scene, const Light& light, const Camera& camera, float aspect,
                               int mapSize) {
  if (light.type != Light::Type::Directional) return fitLightView(scene, light, mapSize);
  const glm::vec3 centre = 0.5f * (scene.boundsMin + scene.boundsMax);
  const float radius = std::max(0.5f * glm::length(scene.boundsMax - scene.boundsMin), 1e-4f);

  // The view frustum over the depths where the scene's box can be (an
  // infinite far plane ends there too).
  const glm::mat4 cameraViewFromWorld = camera.viewFromWorld();
  const Hexahedron sceneBox = boxCorners(scene.boundsMin, scene.boundsMax);
  float farthest = 0.0f;
  for (const glm::vec3& corner : sceneBox)
    farthest = std::max(farthest, -(cameraViewFromWorld * glm::vec4(corner, 1.0f)).z);
  const float farDepth = std::min(camera.farPlane, farthest);
  if (!(farDepth > camera.nearPlane)) return fitLightView(scene, light, mapSize);  // the scene is behind

  // What the camera sees of the scene's box, in the light's view space.
  const float tolerance = radius * 1e-5f;
  const std::vector<glm::vec3> seen =
      intersectionCorners(frustumCorners(camera, aspect, camera.nearPlane, farDepth), sceneBox, tolerance);
  if (seen.empty()) return fitLightView(scene, light, mapSize);
  const glm::mat4 viewFromWorld = directionalViewFromWorld(light, centre, radius);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const glm::vec3& p : seen) {
    const glm::vec3 pView(viewFromWorld * glm::vec4(p, 1.0f));
    lo = glm::min(lo, pView);
    hi = glm::max(hi, pView);
  }
  // Towards the light (view +z) as far as the scene's box goes: every caster.
  for (const glm::vec3& corner : sceneBox) hi.z = std::max(hi.z, (viewFromWorld * glm::vec4(corner, 1.0f)).z);

  // A margin of a thousandth of the extent (at least the tolerance) keeps
  // receivers on the box's sides inside the map despite rounding.
  const float extent = std::max({hi.x - lo.x, hi.y - lo.y, 2.0f * tolerance});
  const glm::vec3 margin(std::max(1e-3f * extent, tolerance));
  lo -= margin;
  hi += margin;
  LightView view;
  view.clipFromWorld = glm::orthoRH_NO(lo.x, hi.x, lo.y, hi.y, -hi.z, -lo.z) * viewFromWorld;
  view.texelWorldSize = std::max(hi.x - lo.x, hi.y - lo.y) / float(mapSize);
  return view;
}

int mapSizeParameter(const ParameterSet& parameters, std::string_view technique) {
  const float size = parameters.number("size");
  if (!(size >= 16 && size <= float(raster::kMaxFramebufferSide)) || size != std::floor(size)) {
    throw InputError(std::string(technique) + ": size must be a whole number of texels in [16, " +
                     std::to_string(raster::kMaxFramebufferSide) + "]");
  }
  return int(size);
}

void renderLightDepthMap(RenderContext& context, std::span<const DrawItem> items, const LightView& view, int size,
                         const raster::RenderState& state, bool recordCasters, LightDepthMap& map,
                         std::span<const float> peelBehind) {
  raster::Rasterizer& rasterizer = context.rasterizer;
  const bool peel = !peelBehind.empty();
  if (peel && peelBehind.size() != size_t(size) * size_t(size)) {
    throw std::invalid_argument("renderLightDepthMap: the layer to peel behind is not size x size");
  }
  // Role names keep the two layouts apart in the pool (a depth-only map is
  // a quarter of the memory).
  raster::Framebuffer& target = recordCasters
                                    ? context.framebuffers.get("light-depth-casters", {size, size, 1, true, false})
                                    : context.framebuffers.get("light-depth", {size, size, 0, true, false});
  raster::ClearValues clear;
  clear.color = glm::vec4(-1.0f);
  rasterizer.queueClear(target, clear);
  const glm::mat4 clipFromWorld = view.clipFromWorld;
  for (const DrawItem& item : items) {
    const MeshInstance& mesh = *item.mesh;
    const Material& material = *item.material;
    const Texture* texture = item.baseColorTexture;
    // Alpha-masked texels let light through, as the truth's shadow rays see
    // them; blended surfaces cast like opaque ones (the truth's rule too).
    const bool masked = material.alphaMode == Material::AlphaMode::Mask;
    const bool sampleAlpha = masked && texture;
    raster::DrawCall call;
    call.state = state;
    // Without a texture to sample, positions are all the pass reads.
    const MeshInstance::PositionStream stream =
        sampleAlpha ? MeshInstance::PositionStream{mesh.positions, mesh.indices} : mesh.positionStream();
    call.vertexCount = uint32_t(stream.positions.size());
    call.indices = stream.indices;
    call.varyingCount = sampleAlpha ? 2 : 0;
    call.vertexShader = [&mesh, positions = stream.positions, clipFromWorld, sampleAlpha](uint32_t i,
                                                                                       raster::VertexOut& out) {
      out.clip = clipFromWorld * glm::vec4(positions[i], 1.0f);
      if (sampleAlpha) {
        out.varyings[0] = mesh.texcoords[i].x;
        out.varyings[1] = mesh.texcoords[i].y;
      }
    };
    if (masked || recordCasters || peel) {
      call.shaderMayDiscard = masked || peel;
      const float id = float(item.meshId);
      call.fragmentShader = [&material, texture, masked, id, peelBehind, size](const raster::FragmentIn& in,
                                                                             raster::FragmentOut& out) {
        // Peeling: the same view rasterizes a surface to the same depth
        // bits, so the previous layer's own fragments compare equal.
        if (!peelBehind.empty() && in.depth <= peelBehind[size_t(in.y) * size_t(size) + size_t(in.x)]) return false;
        if (masked) {
          float alpha = material.baseColorFactor.a;
          if (texture) alpha *= texture->sample({in.varyings[0], in.varyings[1]}).a;
          if (alpha < material.alphaCutoff) return false;
        }
        out.color[0] = glm::vec4(id);
        return true;
      };
    }
    rasterizer.draw(target, std::move(call));
  }
  rasterizer.finish();

  map.size = size;
  map.view = view;
  // The map takes the framebuffer's plane and leaves it its own old one of
  // the same size, cleared at the next pass: no copy, no fresh pages.
  if (map.depth.size() == target.depth().size()) {
    map.depth.swap(target.depth());
  } else {
    map.depth.assign(target.depth().begin(), target.depth().end());
  }
  if (recordCasters) {
    const auto& ids = target.color(0);
    map.caster.resize(ids.size());
    for (size_t t = 0; t < ids.size(); ++t) map.caster[t] = int32_t(ids[t].x);
  } else {
    map.caster.clear();
  }
}

std::optional<MapPoint> toMap(const LightView& view, int size, const glm::vec3& pWorld) {
  const glm::vec4 clip = view.clipFromWorld * glm::vec4(pWorld, 1.0f);
  if (!(clip.w > 0.0f)) return std::nullopt;  // behind a perspective light
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  if (!(std::abs(ndc.x) <= 1.0f && std::abs(ndc.y) <= 1.0f && ndc.z <= 1.0f)) return std::nullopt;
  return windowPoint(clip, size);
}

std::optional<glm::vec2> receiverPlaneDepthGradient(const LightView& view, int size, const glm::vec3& pWorld,
                                                    const glm::vec3& normal) {
  // Two tangents of the plane, about a texel long (the plane maps to a plane
  // at any step); doubles keep the differences clean of rounding.
  const glm::dvec3 n = glm::normalize(glm::dvec3(normal));
  const glm::dvec3 tangentU = glm::normalize(glm::cross(n, glm::dvec3(anyPerpendicular(normal))));
  const glm::dvec3 tangentV = glm::cross(n, tangentU);
  const double step = std::max(double(view.texelWorldSize), 1e-6);
  const glm::dmat4 clipFromWorld(view.clipFromWorld);
  // Map texels (x right, y down) and window depth, up to a constant offset.
  auto toTexels = [&](const glm::dvec3& p) -> std::optional<glm::dvec3> {
    const glm::dvec4 clip = clipFromWorld * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0)) return std::nullopt;
    return glm::dvec3(0.5 * double(size) * clip.x / clip.w, -0.5 * double(size) * clip.y / clip.w, 0.5 * clip.z / clip.w);
  };
  const glm::dvec3 p(pWorld);
  const auto origin = toTexels(p), alongU = toTexels(p + step * tangentU), alongV = toTexels(p + step * tangentV);
  if (!origin || !alongU || !alongV) return std::nullopt;

  // Solve the 2x2 system (du, dv) -> d(depth) for the gradient over x, y.
  const glm::dvec3 du = *alongU - *origin, dv = *alongV - *origin;
  const double det = du.x * dv.y - dv.x * du.y;
  const double scale = glm::length(glm::dvec2(du)) * glm::length(glm::dvec2(dv));
  // det / scale is the sine of the angle between the two tangents' images
  // in the map, 0 when the light sees the plane edge-on (both fall on one
  // line); below 1e-5 the gradient is beyond what float depths extrapolate.
  if (!(std::abs(det) > 1e-5 * scale)) return std::nullopt;
  return glm::vec2(float((du.z * dv.y - dv.z * du.y) / det), float((du.x * dv.z - dv.x * du.z) / det));
}

glm::vec3 biasedReceiver(const Light& light, const LightView& view, const glm::vec3& pWorld, const glm::vec3& normal,
                         float constantBiasWorld, float normalOffsetTexels) {
  glm::vec3 p = pWorld + normal * (normalOffsetTexels * view.texelWorldSize);
  return p + directionToLight(light, p) * constantBiasWorld;
}

std::vector<TechniqueParameter> depthBiasParameters() {
  return {
      {"constant_bias", "0.02", "world units", "the receiver moves this far towards the light before the test"},
      {"slope_bias", "1.5", "GL polygon offset factor", "slope-scaled bias of the light pass"},
      {"offset_units", "2", "depth-resolution steps", "GL polygon offset units of the light pass"},
      {"normal_offset", "0", "texels", "the receiver moves this many map texels along its normal"},
  };
}

DepthBias depthBiasFrom(const ParameterSet& parameters) {
  return {parameters.number("constant_bias"), parameters.number("slope_bias"), parameters.number("offset_units"),
          parameters.number("normal_offset")};
}

raster::RenderState lightPassState(const DepthBias& bias) {
  raster::RenderState state;
  state.depth.testEnabled = true;
  state.polygonOffset = {true, bias.slopeFactor, bias.offsetUnits};
  return state;
}

std::optional<MapPoint> receiverInMap(const Light& light, const LightDepthMap& map, const glm::vec3& pWorld,
                                      const glm::vec3& normal, const DepthBias& bias) {
  const glm::vec3 receiver =
      biasedReceiver(light, map.view, pWorld, normal, bias.constantWorld, bias.normalOffsetTexels);
  return toMap(map.view, map.size, receiver);
}

ShadowSample compareNearest(const LightDepthMap& map, const MapPoint& point) {
  const Texel texel = nearestTexel(map.size, point);
  if (point.depth <= map.depthAt(texel.x, texel.y)) return {1.0f, -1};
  return {0.0f, map.casterAt(texel.x, texel.y)};
}

void renderShadowedFrame(RenderContext& context, const FrameRequest& request, std::span<const DrawItem> items,
                         const std::function<ReceiverTest(const Light& light)>& prepareLight, Frame& frame) {
  raster::Rasterizer& rasterizer = context.rasterizer;

  // The camera's G-buffer first: the points to test.
  raster::Framebuffer& gbuffer = drawCameraGBuffer(context, request, items, frame);
  const size_t lightCount = request.lights.size();
  const size_t pixels = size_t(frame.width) * size_t(frame.height);
  if (request.recordShadowCasters) frame.shadowCaster.assign(pixels * lightCount, -1);

  // Per light: its maps, then the test for every covered pixel (each row
  // writes only its own pixels: the same bytes for any thread count).
  for (size_t l = 0; l < lightCount; ++l) {
    const ReceiverTest test = prepareLight(request.lights[l]);
    const int width = frame.width;
    rasterizer.parallelFor(frame.height, [&](int y) {
      for (size_t p = size_t(y) * size_t(width), end = p + size_t(width); p < end; ++p) {
        if (frame.position[p].w <= 0.0f) continue;
        const ShadowSample sample = test(glm::vec3(frame.position[p]), glm::vec3(frame.normal[p]));
        frame.visibility[p * lightCount + l] = sample.visibility;
        if (request.recordShadowCasters) frame.shadowCaster[p * lightCount + l] = sample.caster;
      }
    });
  }
  shadeLambert(rasterizer, gbuffer, request.lights, frame);
  drawCameraBlendedSurfaces(context, request, items, gbuffer, frame);
}

ReceiverTest lightDepthMapTest(RenderContext& context, std::span<const DrawItem> items, const Scene& scene,
                               const Light& light, int size, const DepthBias& bias, bool recordCasters,
                               MapComparison compare, LightDepthMap& map) {
  renderLightDepthMap(context, items, fitLightView(scene, light, size), size, lightPassState(bias), recordCasters, map);
  return [&light, &map, bias, compare = std::move(compare)](const glm::vec3& pWorld, const glm::vec3& normal) {
    const std::optional<MapPoint> point = receiverInMap(light, map, pWorld, normal, bias);
    return point ? compare(map, *point) : ShadowSample{};
  };
}

void renderWithLightDepthMaps(RenderContext& context, const FrameRequest& request, int size, const DepthBias& bias,
                              const MapComparison& compare, Frame& frame) {
  const std::vector<DrawItem> items = makeDrawList(*request.scene);
  LightDepthMap& map = context.scratch<LightDepthMap>("light-depth-map");
  renderShadowedFrame(
      context, request, items,
      [&](const Light& light) {
        return lightDepthMapTest(context, items, *request.scene, light, size, bias, request.recordShadowCasters,
                                 compare, map);
      },
      frame);
}

}  // namespace sl
