// What every shadow-map technique shares (lecture, "Shadow Maps"): the
// light's view fitted to the scene, the depth map rendered from it by the
// project's rasterizer (with the id of the mesh that wrote each texel, so the
// diff report can tell self-shadowing acne from other false shadow), and the
// receiver's way into the map with the classic biases.
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "pipeline/passes.h"
#include "pipeline/render_context.h"
#include "pipeline/scene.h"
#include "techniques/technique.h"

namespace sl {

// The light's clip-from-world matrix and the world size of one map texel at
// the fitted volume's centre.
struct LightView {
  glm::mat4 clipFromWorld{1.0f};
  float texelWorldSize = 0.0f;
};

// A view that sees the whole scene: orthographic for directional lights,
// fitted to the bounding sphere; perspective for spot lights (the cone) and
// point lights (a frustum from the light holding the bounding sphere).
LightView fitLightView(const Scene& scene, const Light& light, int mapSize);

// A view that spends the map on what the camera sees ("fit to the view
// frustum" with near/far planes from the scene's bounds: Microsoft, "Common
// Techniques to Improve Shadow Depth Maps", 2012). Directional lights: the orthographic box, in
// the same light orientation as fitLightView, whose sides hold the camera's
// view frustum clipped to the scene's bounds (the exact convex intersection;
// an infinite far plane ends at the bounds), and whose near plane is pulled
// towards the light to the scene's bounds, so every caster of a visible
// receiver is in the map. Point and spot lights: fitLightView (their frustum
// already starts at the light; fitting it to the view is not done here).
// Falls back to fitLightView when the view holds nothing of the bounds.
// `aspect` is the camera image's width / height.
LightView fitLightViewToCamera(const Scene& scene, const Light& light, const Camera& camera, float aspect,
                               int mapSize);

// The map side from the technique's `size` parameter: a whole number of
// texels in [16, 16384], else InputError naming the technique.
int mapSizeParameter(const ParameterSet& parameters, std::string_view technique);

// A depth map rendered from a light. Window depth in [0, 1] (1: nothing),
// row 0 at the top, as the rasterizer writes it; caster[t] is the mesh id
// of the surface that wrote texel t, -1 for none (empty unless requested).
struct LightDepthMap {
  int size = 0;
  LightView view;
  std::vector<float> depth;
  std::vector<int32_t> caster;

  float depthAt(int x, int y) const { return depth[size_t(y) * size_t(size) + size_t(x)]; }
  int32_t casterAt(int x, int y) const { return caster.empty() ? -1 : caster[size_t(y) * size_t(size) + size_t(x)]; }
};

// Renders every opaque and masked item's depth from `view` with `state`
// (depth test, polygon offset, cull...; single-sided materials cull back
// faces when the state does not cull), into `map` (memory reused). With
// recordCasters the pass also writes the mesh id per texel. With
// peelBehind (size x size window depths from the same view, a previous
// layer's), fragments at or in front of that depth at their texel are
// discarded: depth peeling, the map then holds the next layer.
void renderLightDepthMap(RenderContext& context, std::span<const DrawItem> items, const LightView& view, int size,
                         const raster::RenderState& state, bool recordCasters, LightDepthMap& map,
                         std::span<const float> peelBehind = {});

// A world point in the map: continuous texel coordinates (x right, y down,
// texel centres at +0.5) and window depth. nullopt when the point lies
// outside the light's frustum (beside the map, beyond its far plane, or
// behind a perspective light): such points are lit by convention.
struct MapPoint {
  float x = 0.0f, y = 0.0f;
  float depth = 0.0f;
};
std::optional<MapPoint> toMap(const LightView& view, int size, const glm::vec3& pWorld);
// The map point of a light-clip position (w > 0), without the frustum test:
// what toMap computes once the point is in the light's clip space (a
// shader's interpolated light-clip varying). Inline, so that a shader's
// loop over a run of fragments vectorises it.
inline MapPoint windowPoint(const glm::vec4& clip, int size) {
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  MapPoint point;
  point.x = (ndc.x * 0.5f + 0.5f) * float(size);
  point.y = (0.5f - ndc.y * 0.5f) * float(size);
  point.depth = ndc.z * 0.5f + 0.5f;
  return point;
}

// The texel a map point falls in (GL NEAREST); a point on the map's right or
// bottom edge takes the last column or row.
struct Texel {
  int x = 0, y = 0;
};
inline Texel nearestTexel(int size, const MapPoint& point) {
  return {std::min(int(point.x), size - 1), std::min(int(point.y), size - 1)};
}

// Receiver-plane depth bias (Isidoro 2006, "Shadow Mapping: GPU-based Tips
// and Techniques", GDC): the gradient of the map's window depth along the
// receiver's own plane (through pWorld, face normal `normal`), per texel of
// x and y: receiver depth at texel (x', y') = depth + dot(gradient, (x', y')
// - (x, y)). Exact for planes, for orthographic and perspective lights
// alike (a projective map keeps planes planar). nullopt when the light sees
// the plane edge-on (or the point is at or behind a perspective light).
std::optional<glm::vec2> receiverPlaneDepthGradient(const LightView& view, int size, const glm::vec3& pWorld,
                                                    const glm::vec3& normal);

// The receiver moved by the normal offset (texels of the map, along the
// surface's face normal) and the constant bias (world units towards the
// light), the two biases applied before the transform into the map.
glm::vec3 biasedReceiver(const Light& light, const LightView& view, const glm::vec3& pWorld, const glm::vec3& normal,
                         float constantBiasWorld, float normalOffsetTexels);

// The bias parameters every depth-map technique declares, with shadow-map's
// defaults: constant_bias (world units), slope_bias (GL polygon offset
// factor), offset_units (depth-resolution steps), normal_offset (texels).
std::vector<TechniqueParameter> depthBiasParameters();

struct DepthBias {
  float constantWorld = 0.0f;       // the receiver moves this far towards the light
  float slopeFactor = 0.0f;         // glPolygonOffset factor of the light pass
  float offsetUnits = 0.0f;         // glPolygonOffset units of the light pass
  float normalOffsetTexels = 0.0f;  // the receiver moves this many texels along its normal
};
DepthBias depthBiasFrom(const ParameterSet& parameters);

// The light pass's state: depth test LESS with writes, the bias's polygon
// offset, no culling (every face casts, as every surface stops the truth's
// shadow rays).
raster::RenderState lightPassState(const DepthBias& bias);

// The receiver's point in the map: biasedReceiver, then toMap.
std::optional<MapPoint> receiverInMap(const Light& light, const LightDepthMap& map, const glm::vec3& pWorld,
                                      const glm::vec3& normal, const DepthBias& bias);

// What a shadow test found at one receiver: visibility in [0, 1] and the
// mesh that shadows it (-1: none, or not recorded).
struct ShadowSample {
  float visibility = 1.0f;
  int32_t caster = -1;
};

// The basic comparison (GL NEAREST with COMPARE_REF_TO_TEXTURE, LEQUAL): lit
// when the point's depth is at most the depth of the texel it falls in.
ShadowSample compareNearest(const LightDepthMap& map, const MapPoint& point);

// The frame of a depth-map technique: the camera's G-buffer, then per light
// `prepareLight` (which renders that light's maps and returns the per-point
// test) run on every covered pixel in parallel rows, then the shared Lambert
// shading and blended surfaces. The test gets the G-buffer's world position
// and face normal; Frame::shadowCaster is filled when the request asks.
using ReceiverTest = std::function<ShadowSample(const glm::vec3& pWorld, const glm::vec3& normal)>;
void renderShadowedFrame(RenderContext& context, const FrameRequest& request, std::span<const DrawItem> items,
                         const std::function<ReceiverTest(const Light& light)>& prepareLight, Frame& frame);

// The 2D path for one light: renders its map (fitLightView, lightPassState)
// into `map` and returns the test that moves a receiver into it
// (receiverInMap) and judges it with `compare`; outside the light's frustum
// a receiver is lit. `map` and `light` must outlive the test.
using MapComparison = std::function<ShadowSample(const LightDepthMap& map, const MapPoint& point)>;
ReceiverTest lightDepthMapTest(RenderContext& context, std::span<const DrawItem> items, const Scene& scene,
                               const Light& light, int size, const DepthBias& bias, bool recordCasters,
                               MapComparison compare, LightDepthMap& map);

// A whole frame of a technique with one 2D map per light (shadow-map, pcf):
// renderShadowedFrame with lightDepthMapTest for every light.
void renderWithLightDepthMaps(RenderContext& context, const FrameRequest& request, int size, const DepthBias& bias,
                              const MapComparison& compare, Frame& frame);

}  // namespace sl
