// pcf: percentage-closer filtering (Reeves, Salesin and Cook 87, "Rendering
// Antialiased Shadows with Depth Maps"), the lecture's "Percentage Closer
// Filtering": the shadow map's depth comparisons are filtered, not its depths,
// so a pixel near a shadow edge gets the fraction of its neighbourhood that
// is lit.
//
// Passes: those of shadow-map (techniques/shadow_map.h), the same map and
// biases; only the test differs. Per light a depth pass into a size x size
// map (directional: orthographic box around the scene; spot: its cone;
// point: one perspective frustum holding the scene), then per pixel the
// biased receiver (normal offset, then constant bias) is compared with the
// map at several taps and the lit fraction is its visibility in [0, 1].
//
// Each tap is one GL LINEAR depth comparison (GL 4.5 §8.22.1, a
// sampler2DShadow with LINEAR filtering, LEQUAL): at continuous texel
// coordinates (x, y) (texel centres at +0.5), with i0 = floor(x - 0.5),
// a = (x - 0.5) - i0 and likewise j0, b for y, the four texels (i0, j0),
// (i0+1, j0), (i0, j0+1), (i0+1, j0+1) are compared and the results
// weighted (1-a)(1-b), a(1-b), (1-a)b, ab. Texels beyond the map's edge
// are its edge texels (CLAMP_TO_EDGE); points outside the light's frustum
// are lit, as in shadow-map.
//   taps=grid     kernel x kernel taps at whole-texel offsets -h..h
//                 (h = (kernel-1)/2) around the point, weighted equally.
//                 Summed, that is a (kernel+1) x (kernel+1) texel footprint
//                 with separable weights: per axis (1-a)/k, 1/k (k-1 times),
//                 a/k, starting at texel i0 - h. kernel=1 is one GL LINEAR
//                 comparison: the bilinear blend of the four comparisons
//                 around the point. Where those four agree it equals
//                 shadow-map's nearest-texel result (the nearest texel is one
//                 of them, with weight >= 1/4), so kernel=1 only changes
//                 pixels whose 2x2 footprint straddles an edge.
//   taps=poisson  `samples` taps at the points of a fixed Poisson disk
//                 (best-candidate dart throwing, fixed seed, the first point
//                 at the centre) scaled to a radius of kernel/2 texels,
//                 weighted equally. The same disk at every pixel: no noise.
// The visibility is (sum of lit weights) / (sum of weights), both summed in
// the same order: where every comparison of the footprint agrees it is
// exactly 1 or 0, the hard shadow map's value.
//
// Parameters (units):
//   size            map side, texels (default 2048)
//   constant_bias, slope_bias, offset_units, normal_offset: as shadow-map
//                   (world units, polygon offset factor, depth-resolution
//                   steps, texels; defaults 0.02, 1.5, 2, 0)
//   kernel          filter width, texels: odd, 1..15 (default 3)
//   taps            grid | poisson (default grid)
//   samples         poisson taps, 1..64 (default 16; grid ignores it)
// Frame::shadowCaster: the caster of the heaviest occluding comparison
// (the first in tap order on ties), -1 when every comparison is lit.
// Expected artifacts: shadow-map's, with edges softened over a constant
// width in texels (not a penumbra that grows with the occluder's distance).
// PCF acne: the taps compare the receiver with texel centres up to
// reach + 1 texels away per axis (reach (kernel-1)/2 for the grid, kernel/2
// for Poisson), which on a plane of depth slope m per texel lie up to
// 2 (reach + 1) m nearer the light; GL's polygon offset adds only
// slope_bias * m (m = max(|dz/dx|, |dz/dy|)). With slope_bias below
// 2 (reach + 1) (grid: kernel + 1) lit slopes get a moire of partial shadow,
// mostly above the 0.5 threshold, so the false counts hardly show it and the
// visibility error (MAE) does; a slope bias that large trades it for
// peter-panning at contact. Near a convex silhouette the footprint reaches
// surfaces nearer the light (a box's top seen from its side): a lit rim
// shows partial shadow there too.
#pragma once

#include <vector>

#include <glm/vec2.hpp>

#include "techniques/light_depth_map.h"
#include "techniques/technique.h"

namespace sl {

struct PcfFilter {
  enum class Taps { Grid, Poisson };
  int kernel = 3;  // odd, texels
  Taps taps = Taps::Grid;
  std::vector<glm::vec2> offsetsTexels;  // every tap's offset from the point, in texels
};

// The filter of the parameters kernel, taps and samples; InputError for an
// even, out-of-range or fractional kernel, unknown taps or a bad sample count.
PcfFilter pcfFilterFrom(const ParameterSet& parameters);

// `count` points in the unit disk: the centre first, then each the best of
// 16 * (points so far) candidates (the one farthest from the points so far),
// from a fixed seed. The same points on every platform.
std::vector<glm::vec2> poissonDisk(int count);

// The filtered comparison of the point with the map.
ShadowSample pcfSample(const LightDepthMap& map, const MapPoint& point, const PcfFilter& filter);

// pcfSample's visibility of `count` points (x[k], y[k], depth[k]) at once,
// for a shader that shades runs of fragments: the same sums in the same
// order, so each value is pcfSample's bit for bit, without the caster
// (pcfSample of a map without casters is a run of one).
void pcfVisibilityRun(const LightDepthMap& map, const PcfFilter& filter, int count, const float* x, const float* y,
                      const float* depth, float* visibility);

class PcfTechnique : public Technique {
 public:
  std::string_view name() const override { return "pcf"; }
  std::string_view summary() const override {
    return "shadow map with percentage-closer filtering: grid or Poisson taps, each a bilinear depth comparison";
  }
  std::vector<TechniqueParameter> parameters() const override;
  using Technique::render;
  void render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
              Frame& frame) const override;
};

}  // namespace sl
