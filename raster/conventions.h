// Conventions of the shadowlab rasterizer, stated once and asserted where used.
//
// Everything that a reader of another renderer would have to guess (pixel
// centres, row order, winding, depth range, sub-pixel precision, tile size)
// is a named constant here. Code that relies on one of them includes this
// header and says so.
#pragma once

#include <cmath>
#include <cstdint>

namespace sl::raster {

// Framebuffer storage: row 0 is the TOP row of the image (as image files
// store it). GL window coordinates have y up from the bottom; the viewport
// transform (stage2_clip) maps y_ndc = +1 to the top row, so an image written
// row by row looks as it would on a GL screen.
inline constexpr bool kRowZeroIsTop = true;

// Pixel (i, j) (column i, row j from the top) is sampled at (i + 0.5, j + 0.5)
// in image coordinates: GL 4.5 §14.6.1, fragment centres at half-integers.
inline constexpr float kPixelCenterOffset = 0.5f;

// Fixed-point window coordinates: 8 sub-pixel bits (GL requires at least 4;
// GL 4.5 Table 23.55 SUBPIXEL_BITS). Vertex positions are snapped once, by
// round-to-nearest, and all coverage arithmetic is exact in integers.
inline constexpr int kSubpixelBits = 8;
inline constexpr int32_t kSubpixelScale = 1 << kSubpixelBits;

// A window coordinate in pixels snapped to fixed point: rounded to nearest,
// halves away from zero, as std::llround rounds. It is written with trunc
// so that a loop of it vectorises (stage 1 snaps a block of vertices at
// once); it is exact, since v - trunc(v) is representable for every double.
// Returns the integer as a double.
inline double snapToSubpixels(double pixels) {
  const double v = pixels * kSubpixelScale, whole = std::trunc(v), fraction = v - whole;
  return whole + double(fraction >= 0.5) - double(fraction <= -0.5);
}

// Largest framebuffer side. GL's MAX_VIEWPORT_DIMS is at least 16384.
inline constexpr int kMaxFramebufferSide = 16384;

// Guard band: triangles whose vertices fall within this many pixels of the
// framebuffer in x and y are rasterised without clipping in x/y; beyond it
// they are clipped against the guard-band planes in homogeneous space.
// Overflow budget: |window coordinate| < kMaxFramebufferSide + kGuardBandPixels
// = 2^14 + 2^15 < 2^16 pixels, i.e. < 2^24 in fixed point, so coordinate
// differences are < 2^25 and an edge-function product is < 2^50: int64 holds
// it with room to step across a tile.
inline constexpr int kGuardBandPixels = 1 << 15;
static_assert(kMaxFramebufferSide + kGuardBandPixels <= (1 << 16));
static_assert((1 << 16) * kSubpixelScale <= (1 << 24));

// Default screen tile side in pixels. Any tile size (a multiple of 8 from 8
// to 512) gives bit-identical output; this one is a speed choice.
inline constexpr int kDefaultTileSize = 64;
inline constexpr int kMinTileSize = 8;
inline constexpr int kMaxTileSize = 512;

// Front faces are counter-clockwise in GL window coordinates (y up) unless the
// render state says otherwise (glFrontFace, GL 4.5 §14.6.1).

// Limits of the programmable stages.
inline constexpr int kMaxVaryings = 16;      // floats interpolated per vertex
inline constexpr int kMaxClipPlanes = 8;     // GL_MAX_CLIP_DISTANCES >= 8
inline constexpr int kMaxColorTargets = 4;   // draw buffers, RGBA float each

}  // namespace sl::raster
