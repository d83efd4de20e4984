// What the depth-layer shadow maps share (lecture, "Ameliorating the Bias":
// midpoint, second-depth and dual-depth shadow maps "need depth peeling of
// 1st & 2nd layer"): the two surfaces nearest to the light per texel, and the
// frame that compares every visible point against a depth chosen from them.
//
// Layer 1 is the ordinary light depth map (techniques/light_depth_map.h).
// Layer 2 is peeled (Everitt, "Interactive Order-Independent Transparency",
// NVIDIA 2001): a second pass from the same view, depth test LESS, whose
// fragment shader discards every fragment at or in front of layer 1's depth
// at its texel. Both passes draw every face (no culling) without polygon
// offset, so a surface rasterizes to the same depth bits in both and layer 1's
// own fragments are peeled away exactly. Where only one surface covers a
// texel, layer 2 keeps its clear value 1 (the far plane).
#pragma once

#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "pipeline/passes.h"
#include "pipeline/render_context.h"
#include "techniques/light_depth_map.h"
#include "techniques/technique.h"

namespace sl {

// Window depths of the light pass, size x size, row 0 at the top. Every
// texel holds second >= first; second is 1 where there is no second surface.
struct DepthLayers {
  LightDepthMap first;   // with caster ids when requested
  LightDepthMap second;  // depth only
};

// Renders both layers of every opaque and masked item as seen from `view`.
void renderDepthLayers(RenderContext& context, std::span<const DrawItem> items, const LightView& view, int size,
                       bool recordCasters, DepthLayers& layers);

// The parameters every depth-layer technique declares: size (texels),
// constant_bias (world units, default 0), normal_offset (texels, default 0).
std::vector<TechniqueParameter> depthLayerParameters();

struct DepthLayerSettings {
  int size = 0;                     // map side, texels
  float constantBiasWorld = 0.0f;   // the receiver moves this far towards the light
  float normalOffsetTexels = 0.0f;  // the receiver moves this many texels along its normal
};
DepthLayerSettings depthLayerSettings(const ParameterSet& parameters, std::string_view technique);

// The window depth a receiver falling in texel (tx, ty) is compared against:
// lit when its depth is at most this. Made once per light from its layers.
using LayerThreshold = std::function<float(int tx, int ty)>;
using LayerThresholdForLight = std::function<LayerThreshold(const DepthLayers& layers)>;

// The frame of a depth-layer technique: the camera's G-buffer; per light its
// two layers, then for every covered pixel the biased receiver in the map,
// nearest texel, compared against the threshold (Frame::shadowCaster gets
// layer 1's mesh when asked); then the shared shading and blended surfaces.
void renderDepthLayerShadows(RenderContext& context, const FrameRequest& request, const DepthLayerSettings& settings,
                             const LayerThresholdForLight& thresholdForLight, Frame& frame);

}  // namespace sl
