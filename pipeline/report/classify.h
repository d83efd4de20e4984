// Pixel classification: a technique's frame judged against the ground truth
// (pipeline/truth/ground_truth.h) for the same view, pixel by pixel, for one
// light.
//
// Every covered pixel whose primary ray agrees (truth.primaryMismatch == 0)
// and whose surface faces the light is "counted" and falls in exactly one
// class. A surface facing away from the light (n . l <= 0, n the face normal
// turned towards the eye) is not judged: no technique and no truth can light
// it, Lambert's cosine darkens it whatever the shadow says; it is counted as
// "facing away" (a shadow map's acne on such surfaces is invisible).
//
//
//   correct lit        technique lit,      truth lit
//   correct shadowed   technique shadowed, truth shadowed
//   false shadow       technique shadowed, truth lit, split into
//     acne             self-shadowing: the surface is shadowed by itself.
//                      When the technique reports its casters
//                      (Frame::shadowCaster), acne is a false shadow whose
//                      caster is the receiver's own mesh. When it does not,
//                      every false shadow on a light-facing surface is acne:
//                      truth lit means no mesh at all lies between the point
//                      and the light, so a depth comparison can only have
//                      found the receiver's own surface: the lecture's "need
//                      a tolerance threshold (depth bias) when comparing
//                      depths to avoid surface self shadowing"
//                      (../shared/lecture-shadows-reflections.txt, "Shadow
//                      Maps - Problems" and "Bias"). Doubt: a filter kernel
//                      that blurs a shadow past its edge is then counted as
//                      acne; the aliasing tag below separates most of those.
//     other            a false shadow whose reported caster is another mesh.
//   false light        technique lit, truth shadowed, split into
//     contact          light leaking / peter-panning at contact: the truth's
//                      first occluder is closer than contactDistance (a
//                      fraction of the scene's bounds diagonal, 2 % by
//                      default): a bias that lifts the shadow off the
//                      receiver loses it first where occluder and receiver
//                      touch.
//     other            every other missed shadow (a receiver a planar
//                      technique does not handle, say).
//
// Each false pixel is also tagged "aliasing" when a true shadow boundary lies
// within aliasingRadius pixels (Chebyshev distance), else "bias/algorithm".
// A pixel is on a true boundary when it is covered and one of its four
// neighbours is covered and has the other truth state (both sides count).
//
// Lit means visibility >= 0.5 (kLitThreshold), for the technique and the
// truth alike. The shadow fractions are also compared directly: mean
// absolute and RMS error over the counted pixels (the figures for soft
// techniques; for hard ones they equal sqrt/fraction of the false pixels).
//
// Stencil techniques: an ExpectedStencil function gives the count a correct
// stencil holds at a pixel (one of the three below, chosen by the technique's
// counting method); the histogram is of (stencil - expected) in 8-bit
// wrapping arithmetic, read as a signed value in [-128, 127], since GL's
// INCR_WRAP/DECR_WRAP count modulo 256. A pixel whose expected count is a
// nonzero multiple of 256 is listed apart (stencilWrappedToZero): its
// correct 8-bit stencil reads 0, which a technique must take for lit, so the
// false light there is the 8-bit limit, not the technique's error.
//
// Everything is a pure function of its inputs: same inputs, same figures.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "pipeline/frame.h"
#include "pipeline/scene.h"
#include "pipeline/truth/ground_truth.h"

namespace sl::report {

inline constexpr float kLitThreshold = 0.5f;

enum class PixelClass : uint8_t {
  Background = 0,  // nothing drawn
  Excluded,        // Embree's primary ray saw another surface
  FacingAway,      // the surface faces away from the light: not judged
  CorrectLit,
  CorrectShadowed,
  FalseShadowAcne,
  FalseShadowOther,
  FalseLightContact,
  FalseLightOther,
  Count
};
const char* pixelClassName(PixelClass c);  // "false_shadow_acne", ...
inline bool isFalse(PixelClass c) { return c >= PixelClass::FalseShadowAcne && c <= PixelClass::FalseLightOther; }

// The count a correct stencil holds at pixel p, from the truth's crossings
// of the segment point -> the judged light (TruthOptions::crossingsLight).
using ExpectedStencil = std::function<int(const truth::TruthFrame& truth, size_t pixel)>;
// Silhouette shadow volumes of closed occluders (z-pass with the eye outside
// every volume, and z-fail): one per occluder passed through, the
// light-facing crossings.
int expectedClosedVolumes(const truth::TruthFrame& truth, size_t pixel);
// One volume per triangle (the counting method for open meshes): every crossing.
int expectedTriangleVolumes(const truth::TruthFrame& truth, size_t pixel);
// Signed per-triangle volumes (front faces +1, back faces -1): light-facing
// minus away-facing crossings.
int expectedSignedVolumes(const truth::TruthFrame& truth, size_t pixel);
// "closed", "triangles", "signed" -> the function above; empty for anything else.
ExpectedStencil expectedStencilByName(const std::string& name);

struct ClassifyOptions {
  int light = 0;               // which light is judged (index into the frame's lights)
  int aliasingRadius = 2;      // pixels (Chebyshev) from a true shadow boundary; >= 0
  float contactDistance = 0;   // world units; false light with a truth occluder closer is "contact"
  ExpectedStencil expectedStencil;  // empty: no stencil check
};

// contactDistance as a fraction of the scene's bounds diagonal (2 % by default).
float contactDistanceFor(const Scene& scene, float fraction = 0.02f);

// Every figure of one classification.
struct ClassCounts {
  int64_t background = 0, excluded = 0, facingAway = 0, counted = 0;
  int64_t correctLit = 0, correctShadowed = 0;
  int64_t falseShadowAcne = 0, falseShadowOther = 0;
  int64_t falseLightContact = 0, falseLightOther = 0;
  // The aliasing tag, per false class: aliasing + bias = the class total.
  int64_t falseShadowAliasing = 0, falseLightAliasing = 0;

  int64_t falseShadow() const { return falseShadowAcne + falseShadowOther; }
  int64_t falseLight() const { return falseLightContact + falseLightOther; }
  int64_t falseTotal() const { return falseShadow() + falseLight(); }
  int64_t aliasing() const { return falseShadowAliasing + falseLightAliasing; }
  int64_t bias() const { return falseTotal() - aliasing(); }
  // Percentage of counted pixels that are false (0 when none is counted).
  double falsePercent() const { return counted ? 100.0 * double(falseTotal()) / double(counted) : 0.0; }
  bool operator==(const ClassCounts&) const = default;
};

// A counted pixel whose stencil differs from the expected count.
struct StencilError {
  size_t pixel = 0;       // row-major index
  int stencil = 0;        // what the technique's stencil holds
  int expected = 0;       // the truth's count (not reduced modulo 256)
  bool atCountEdge = false;  // the true count changes nearby (countEdges)
  bool operator==(const StencilError&) const = default;
};

struct Classification {
  int width = 0, height = 0;
  std::vector<PixelClass> pixelClass;  // per pixel, row 0 at the top
  std::vector<uint8_t> nearBoundary;   // 1 where a true boundary is within the radius
  ClassCounts counts;
  double visibilityMae = 0.0, visibilityRms = 0.0;  // over counted pixels
  bool stencilChecked = false;
  std::map<int, int64_t> stencilErrorHistogram;  // (stencil - expected) -> pixels, counted pixels only
  int64_t stencilCountErrors = 0;                // counted pixels where the difference is not 0
  // Of those, the ones at a count edge (within the aliasing radius): a
  // volume face or a surface edge passes close to the centre, where the
  // rasterizer's fill rule and Embree's ray test may decide it differently
  // (a grazing ray; a face seen almost edge-on grazes several pixels).
  int64_t stencilCountErrorsAtEdges = 0;
  std::vector<StencilError> stencilErrors;  // every one, row-major
  // Counted pixels whose expected count is a nonzero multiple of 256: no
  // 8-bit stencil tells them from 0. Their indices (row-major), increasing.
  int64_t stencilWrappedToZero = 0;
  std::vector<size_t> stencilWrappedToZeroPixels;
};

// Throws std::invalid_argument when the frame and the truth differ in size or
// light count, or the light index is out of range.
Classification classify(const Frame& frame, const truth::TruthFrame& truth, std::span<const Light> lights,
                        const ClassifyOptions& options);

// 1 where a covered pixel has, within `radius` pixels (Chebyshev), one
// without surface or with another expected count, or next to it one of
// another triangle: where a volume face passes close to the pixel's centre,
// or the surface point lies within a pixel of an edge of its triangle (its
// shadow ray starts on the edge of a neighbouring caster, whose coplanar
// light cap the depth test cannot tell from the surface).
std::vector<uint8_t> countEdges(const Frame& frame, const truth::TruthFrame& truth, const ExpectedStencil& expected,
                                int radius);

// The 4-neighbour boundary mask of the truth's lit state for one light (1 on
// both sides of every transition between covered pixels).
std::vector<uint8_t> trueShadowBoundary(const Frame& frame, const truth::TruthFrame& truth, int light);

}  // namespace sl::report
