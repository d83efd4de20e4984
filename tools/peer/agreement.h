// How far llvmpipe's buffers are from shadowlab's after the same workload:
// a real GL implementation as a second opinion on coverage, depth, shading
// and stencil counts. Neither side is the truth; a difference is a pixel to
// look at, not a failure.
#pragma once

#include <nlohmann/json.hpp>

#include "tools/peer/peer_inputs.h"

namespace sl::peer {

// Depths further apart than this count as different: a float32 window depth
// in [0.5, 1) has steps of 2^-24 to 2^-23, so this is about 8 to 16 steps,
// more than two implementations' interpolation orders differ by.
inline constexpr float kDepthTolerance = 1e-6f;
// Depths further apart than this are most likely different surfaces (the
// other side's pixel centre fell on the far side of a silhouette edge), not
// two interpolations of one plane: on a face at 60 degrees to the light a
// 2048 map's depth steps about 5e-4 per texel, and the two sides' planes
// (from snapped or from float vertices) differ by a small fraction of that.
inline constexpr float kSurfaceTolerance = 1e-4f;
// Shades (Lambert * lit, in [0, 1]) further apart than this differ: an 8-bit
// step, more than llvmpipe's fixed-point filter weights move a shade by.
inline constexpr float kShadeTolerance = 1.0f / 256.0f;

// The agreement fields of the JSON line: coverage_only_shadowlab,
// coverage_only_llvmpipe (depth written on one side and not the other:
// depth < 1), depth_differ, depth_max_diff, depth_differ_1e-4 (where both wrote), then, where
// both sides have them, shade_differ, shade_max_diff, stencil_differ,
// stencil_nonzero_shadowlab, stencil_nonzero_llvmpipe.
nlohmann::ordered_json agreementOf(const Planes& shadowlab, const Planes& llvmpipe);

}  // namespace sl::peer
