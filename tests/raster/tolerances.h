// Every tolerance of the rasterizer tests, in one place, each with its reason.
//
// The rule, as in the GL conformance suites (dEQP, piglit): integer results
// are exact. Stencil values, stencil arithmetic and fill-rule coverage have no
// tolerance at all; a pixel set is either the analytic one or a bug. Only
// float results (depth, varyings, blended color) get a bound, and each bound
// below says which rounding it absorbs. Loosening one is a one-line diff here.
#pragma once

#include <algorithm>
#include <cmath>

namespace sl::raster::test::tol {

// --- Depth -----------------------------------------------------------------

// Float32 window depth versus the analytic plane, relative to the largest
// window depth of the triangle's vertices. The rasterizer evaluates the depth
// plane in float from float vertex depths: a handful of roundings of terms no
// larger than the largest vertex depth, so a few ulps of it (2^-24 each in
// [0.5, 1)). 2^-22 is 4 ulps at 1.0, 8 ulps in [0.25, 0.5): dEQP's depth
// tests accept the same order for 32-bit float depth.
inline constexpr double kDepthRelative = 0x1p-22;

// Absolute floor for depths near 0: there the relative bound above degenerates
// and a plane evaluated as a*x + b*y + c still carries c's rounding. 2^-24 is
// one ulp at 0.5 to 1.0.
inline constexpr double kDepthAbsoluteFloor = 0x1p-24;

// Window depth tolerance for a triangle whose largest vertex depth is maxZ.
inline double depth(double maxZ) {
  return std::max(kDepthRelative * std::fabs(maxZ), kDepthAbsoluteFloor);
}

// Vertices that the clipper creates (near plane, user planes, guard band)
// land anywhere and are snapped to 1/2^kSubpixelBits pixel by rounding: a
// displacement of at most half a sub-pixel step per axis. The depth plane of
// the snapped polygon then differs from the analytic one by at most
// |dz/dx| * 2^-9 + |dz/dy| * 2^-9 at the pixel centre (plus the float bound).
// Used only where the geometry is clipped or projected to arbitrary
// positions; tests on grid-aligned vertices use depth() alone.
inline constexpr double kSnapPixels = 0x1p-9;
inline double depthSnapped(double maxZ, double slopeL1PerPixel) {
  return depth(maxZ) + slopeL1PerPixel * kSnapPixels;
}

// --- Polygon offset (GL 4.5 §14.6.5) ---------------------------------------

// The slope term m of o = factor * m + units * r may be computed anywhere in
//   max(|dz/dx|, |dz/dy|) <= m <= sqrt((dz/dx)^2 + (dz/dy)^2)
// (GL 4.5 eq. 14.12 and the paragraph after it). The tests accept the whole
// interval; this relative slack covers the float evaluation of dz/dx, dz/dy
// from the vertex depths (each a few ulps relative).
inline constexpr double kSlopeRelative = 0x1p-16;

// r = 2^(e - 23), e the exponent of the largest depth in the primitive, is
// an exact power of two: the units term is checked to depth() only.

// --- Clipping and pixel sets ------------------------------------------------

// Analytic pixel sets are computed per pixel centre by intersecting its ray
// with the primitive. A centre closer than this (in pixels) to any edge of the
// clipped polygon would be decided by the vertex snap, not by the geometry:
// snapping moves a clipper-made vertex by up to 2^-9 px per axis
// (kSnapPixels), so an edge between two snapped vertices moves by at most
// 2^-9 * sqrt(2) < 0.0028 px; float rounding of the clipper's interpolation
// adds far less at these coordinate sizes. 2^-7 = 0.0078 px is 2.8 times
// that. The tests assert that their geometry leaves no centre that close (in
// x, y or diagonally), so the expected set is unambiguous and compared exactly.
inline constexpr double kEdgeMarginPixels = 0x1p-7;

// --- Varyings (GL 4.5 §14.6.1, eq. 14.9: perspective-correct) ---------------

// Varyings versus the analytic value at the pixel centre, relative to the
// largest |vertex value| of the triangle. Barycentrics come from exact edge
// functions but are then divided and weighted by 1/w in float, roughly ten
// roundings; with a w ratio of up to 10 across the triangle the relative error
// grows by that ratio: 10 * 10 * 2^-24 < 2^-17. 2^-16 leaves a factor 2.
// An affine (not perspective-correct) interpolation errs by > 1e-2 on these
// scenes, so the bound still separates right from wrong by 600x.
inline constexpr double kVaryingRelative = 0x1p-16;

// The same for a triangle clipped at the near plane, whose vertices are not
// on the snap grid (one is behind the eye, and the clipper makes the rest):
// snapping moves each by up to 2^-9 px per axis (kSnapPixels), and the
// clipped polygon is drawn as a fan whose triangles can be slivers, where
// that move is a sizeable part of a triangle's height, so the plane drawn
// tilts away from the analytic one. The largest error measured on the
// test's triangle is 3.5e-4 of its largest value (the same before and after
// stage 1 kept its vertices compactly); 2^-10 = 9.8e-4 is 2.8 times that. A
// clipped vertex that lost its varyings errs by the whole value.
inline constexpr double kClippedVaryingRelative = 0x1p-10;

// --- Blending (GL 4.5 §17.3.8) -----------------------------------------------

// Blend inputs in the tests are dyadic rationals with few bits (multiples of
// 1/16), so every product and sum is exact in float in any evaluation order:
// the expected value is exact. The bound only admits a differently rounded
// but still single-precision evaluation of constant-color factors.
inline constexpr float kBlendAbsolute = 0x1p-20f;

}  // namespace sl::raster::test::tol
