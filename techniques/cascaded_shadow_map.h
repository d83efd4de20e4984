// cascaded-shadow-map: cascaded (parallel-split) shadow maps for directional
// lights, as the lecture describes them ("Cascaded Shadow Maps": one map per
// depth region of the view frustum, finer near the camera; overlap and blend
// to hide the change of resolution; aligned maps for small camera motions).
// Sources: Zhang et al., "Parallel-Split Shadow Maps for Large-scale Virtual
// Environments" (VRCIA 2006) for the splits; Valient, "Stable Cascaded
// Shadow Maps" (ShaderX6, 2008) for the sphere fit and texel snapping.
//
// Passes:
//   1. The camera's G-buffer (the points to test).
//   2. Per directional light, per cascade c: the view frustum's slice
//      [C_c, C_c+1] (extended back over the previous slice's blend zone)
//      bounded by a sphere whose radius depends only on the slice and the
//      field of view; a light-space orthographic box around it, its centre
//      snapped to whole texels (stable = 1), reaching along the light over
//      the whole scene so every caster is in the map; a depth pass into a
//      size x size map with the slope-scaled polygon offset (the layer of
//      techniques/light_depth_map.h). A slice whose box would be wider than
//      the scene's own rectangle across the light gets that rectangle
//      instead (fixed in the world, so as stable): no cascade is coarser
//      than one map over the scene.
//   3. Per pixel: the cascade of its view depth (distance along the view
//      axis); the biased receiver (normal offset in that cascade's texels,
//      constant bias towards the light) compared with the nearest texel; in
//      a blend zone the visibility is mixed linearly with the next
//      cascade's. Beyond max_distance: lit.
//   Spot and point lights: the basic single map of shadow-map (one cascade
//   covering everything, its frustum from fitLightView).
// Parameters (units, defaults):
//   cascades        1..8 (default 4)
//   split           uniform | logarithmic | practical (default practical)
//   lambda          [0, 1]: practical = lambda log + (1 - lambda) uniform (default 0.5)
//   max_distance    world units of view depth the cascades reach; default
//                   (empty) the distance from the eye to the farthest corner
//                   of the scene's bounds, rounded up to 1/64 of its diagonal,
//                   at most the camera's far plane (sceneMaxDistance). Beyond: lit.
//   size            texels, each cascade's map side (default 2048)
//   blend           fraction of each slice, at its far end, where it is mixed
//                   with the next cascade (default 0.1; 0: hard switch)
//   stable          1: sphere fit, texel-snapped; 0: tight fit of the slice's
//                   corners (clipped to the scene's rectangle), not snapped
//                   (shimmers under camera motion) (default 1)
//   constant_bias   world units towards the light (default 0.02)
//   slope_bias      GL polygon offset factor of the light pass (default 1.5)
//   offset_units    GL polygon offset units of the light pass (default 2)
//   normal_offset   texels of the cascade along the normal (default 0.5)
//   show_cascades   1: tint frame.color by cascade: 0 red, 1 green, 2 blue,
//                   3 yellow, 4 magenta, 5 cyan, 6 orange, 7 white, mixed in
//                   blend zones, for the first directional light (default 0)
// Expected artifacts: those of shadow-map (acne, peter-panning, aliasing
// along edges), at a resolution that changes from cascade to cascade (a
// visible seam with blend = 0); with stable = 0, shadow edges crawl as the
// camera moves. With the default max_distance, a camera that travels one
// 1/64 of the scene's diagonal further from its farthest corner re-splits
// the frustum: one frame where every cascade changes (set max_distance to
// avoid it).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "pipeline/passes.h"
#include "techniques/cascade_splits.h"
#include "techniques/light_depth_map.h"
#include "techniques/technique.h"

namespace sl {

class CascadedShadowMapTechnique : public Technique {
 public:
  std::string_view name() const override { return "cascaded-shadow-map"; }
  std::string_view summary() const override {
    return "directional lights: one shadow map per depth slice of the view, stable (texel-snapped), blended";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

// The parameters, checked (InputError naming the problem).
struct CascadeSettings {
  int cascades = 4;
  SplitScheme split = SplitScheme::Practical;
  float lambda = 0.5f;
  std::optional<float> maxDistance;  // nullopt: from the scene's bounds
  int size = 2048;
  float blend = 0.1f;
  bool stable = true;
  float constantBias = 0.02f, slopeBias = 1.5f, offsetUnits = 2.0f, normalOffset = 0.5f;
  bool showCascades = false;
};
CascadeSettings cascadeSettings(const ParameterSet& parameters);

// The camera as the cascades see it.
struct CascadeCamera {
  glm::mat4 viewFromWorld{1.0f};
  float tanHalfFovY = 0.0f, aspect = 1.0f, nearPlane = 0.1f;
  float viewDepth(const glm::vec3& pWorld) const { return -(viewFromWorld * glm::vec4(pWorld, 1.0f)).z; }
};
CascadeCamera cascadeCamera(const FrameRequest& request);

// The default max_distance: the distance from the eye to the farthest
// corner of the scene's bounds (which covers every visible point, and does
// not change when the camera turns), rounded up to a whole number of
// 1/kMaxDistanceSteps of the bounds' diagonal (so that a small translation
// does not change it either), at most the far plane, at least twice the near
// plane.
inline constexpr float kMaxDistanceSteps = 64.0f;
float sceneMaxDistance(const Scene& scene, const glm::vec3& eyeWorld, float nearPlane, float farPlane);

// The cascades of one light: split distances, one light view and map each.
class CascadedShadow {
 public:
  // Fits and renders every cascade (directional light) or the single map
  // (spot, point).
  void build(RenderContext& context, std::span<const DrawItem> items, const FrameRequest& request, const Light& light,
             const CascadeSettings& settings, bool recordCasters);

  int cascadeCount() const { return int(maps_.size()); }
  std::span<const float> splits() const { return splits_; }
  const LightDepthMap& map(int cascade) const { return maps_[size_t(cascade)]; }
  CascadeChoice choose(const glm::vec3& pWorld) const;
  // Visibility (0 or 1) of cascade c at a receiver; 1 outside its map.
  // caster, when given, receives the id of the texel's mesh on a shadow.
  float sample(int cascade, const glm::vec3& pWorld, const glm::vec3& normal, int32_t* caster = nullptr) const;
  // The blended visibility in [0, 1]: chooseCascade, then sample (lit
  // beyond the maximum distance).
  float visibility(const glm::vec3& pWorld, const glm::vec3& normal, int32_t* caster = nullptr) const;

 private:
  Light light_;
  CascadeCamera camera_;
  float blend_ = 0.0f, constantBias_ = 0.0f, normalOffset_ = 0.0f;
  std::vector<float> splits_;
  std::vector<LightDepthMap> maps_;
};

// The cascade that shades each pixel of the frame (chooseCascade's first),
// -1 for background and beyond the maximum distance.
std::vector<int> cascadeIndexPerPixel(const Frame& frame, const CascadeCamera& camera, std::span<const float> splits);

}  // namespace sl
