#include "tools/peer/agreement.h"

#include <algorithm>
#include <cmath>

namespace sl::peer {

nlohmann::ordered_json agreementOf(const Planes& shadowlab, const Planes& llvmpipe) {
  nlohmann::ordered_json fields;
  const size_t pixels = shadowlab.depth.size();
  if (llvmpipe.depth.size() != pixels) throw std::logic_error("peer: read-back sizes differ");

  // Coverage and depth: written means depth below the clear value 1.
  int64_t onlyShadowlab = 0, onlyLlvmpipe = 0, depthDiffer = 0, surfaceDiffer = 0, shadeDiffer = 0;
  double depthMax = 0.0, shadeMax = 0.0;
  const bool shades = !shadowlab.shade.empty() && !llvmpipe.shade.empty();
  for (size_t p = 0; p < pixels; ++p) {
    const bool a = shadowlab.depth[p] < 1.0f, b = llvmpipe.depth[p] < 1.0f;
    onlyShadowlab += a && !b;
    onlyLlvmpipe += b && !a;
    if (!(a && b)) continue;
    const double depth = std::abs(double(shadowlab.depth[p]) - double(llvmpipe.depth[p]));
    depthDiffer += depth > kDepthTolerance;
    surfaceDiffer += depth > kSurfaceTolerance;
    depthMax = std::max(depthMax, depth);
    if (!shades) continue;
    const double shade = std::abs(double(shadowlab.shade[p]) - double(llvmpipe.shade[p]));
    shadeDiffer += shade > kShadeTolerance;
    shadeMax = std::max(shadeMax, shade);
  }
  fields["coverage_only_shadowlab"] = onlyShadowlab;
  fields["coverage_only_llvmpipe"] = onlyLlvmpipe;
  fields["depth_differ"] = depthDiffer;
  fields["depth_max_diff"] = depthMax;
  fields["depth_differ_1e-4"] = surfaceDiffer;
  if (shades) {
    fields["shade_differ"] = shadeDiffer;
    fields["shade_max_diff"] = shadeMax;
  }

  // Stencil counts, compared everywhere.
  if (!shadowlab.stencil.empty() && llvmpipe.stencil.size() == shadowlab.stencil.size()) {
    int64_t differ = 0, nonzeroShadowlab = 0, nonzeroLlvmpipe = 0;
    for (size_t p = 0; p < pixels; ++p) {
      differ += shadowlab.stencil[p] != llvmpipe.stencil[p];
      nonzeroShadowlab += shadowlab.stencil[p] != 0;
      nonzeroLlvmpipe += llvmpipe.stencil[p] != 0;
    }
    fields["stencil_differ"] = differ;
    fields["stencil_nonzero_shadowlab"] = nonzeroShadowlab;
    fields["stencil_nonzero_llvmpipe"] = nonzeroLlvmpipe;
  }
  return fields;
}

}  // namespace sl::peer
