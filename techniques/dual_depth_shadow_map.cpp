#include "techniques/dual_depth_shadow_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/errors.h"
#include "techniques/depth_layers.h"

namespace sl {

namespace {

// The window depth of the point `distanceWorld` behind the map point (texel
// centre of (tx, ty), window depth `depth`) along the light's ray through it:
// unproject it and a point on the far plane (the same ray), step, reproject.
float depthBehind(const LightView& view, const glm::mat4& worldFromClip, int size, int tx, int ty, float depth,
                  float distanceWorld) {
  const float ndcX = (float(tx) + 0.5f) / float(size) * 2.0f - 1.0f;
  const float ndcY = 1.0f - (float(ty) + 0.5f) / float(size) * 2.0f;  // row 0 at the top
  const auto unproject = [&](float windowDepth) {
    const glm::vec4 pWorld = worldFromClip * glm::vec4(ndcX, ndcY, windowDepth * 2.0f - 1.0f, 1.0f);
    return glm::vec3(pWorld) / pWorld.w;
  };
  const glm::vec3 pSurface = unproject(depth), pFar = unproject(1.0f);
  const float length = glm::length(pFar - pSurface);
  if (!(length > 0.0f)) return 1.0f;  // on the far plane already
  const glm::vec3 pBehind = pSurface + (pFar - pSurface) * (distanceWorld / length);
  const glm::vec4 clip = view.clipFromWorld * glm::vec4(pBehind, 1.0f);
  return clip.z / clip.w * 0.5f + 0.5f;
}

}  // namespace

std::vector<TechniqueParameter> DualDepthShadowMapTechnique::parameters() const {
  std::vector<TechniqueParameter> declared = depthLayerParameters();
  declared.insert(declared.begin() + 1, {"max_offset", "4", "texels",
                                         "the threshold lies at most this many map texel sizes behind layer 1"});
  return declared;
}

void DualDepthShadowMapTechnique::render(RenderContext& context, const FrameRequest& request,
                                         const ParameterSet& parameters, Frame& frame) const {
  const DepthLayerSettings settings = depthLayerSettings(parameters, name());
  const float maxOffsetTexels = parameters.number("max_offset");
  if (!(maxOffsetTexels >= 0.0f)) throw InputError(std::string(name()) + ": max_offset must be at least 0 texels");
  renderDepthLayerShadows(context, request, settings, [maxOffsetTexels](const DepthLayers& layers) -> LayerThreshold {
    const LightView& view = layers.first.view;
    const glm::mat4 worldFromClip = glm::inverse(view.clipFromWorld);
    const float maxOffsetWorld = maxOffsetTexels * view.texelWorldSize;
    return [&layers, &view, worldFromClip, maxOffsetWorld](int tx, int ty) {
      // The midpoint, limited to max_offset behind layer 1.
      const float first = layers.first.depthAt(tx, ty), second = layers.second.depthAt(tx, ty);
      if (first >= 1.0f) return 1.0f;  // nothing at this texel
      const float midpoint = 0.5f * (first + second);
      return std::min(midpoint, depthBehind(view, worldFromClip, layers.first.size, tx, ty, first, maxOffsetWorld));
    };
  }, frame);
}

}  // namespace sl
