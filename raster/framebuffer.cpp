#include "raster/framebuffer.h"

#include <algorithm>
#include <string>

#include "raster/simd_dispatch.h"

namespace sl::raster {

namespace {
void checkSide(const char* what, int value) {
  if (value < 1 || value > kMaxFramebufferSide) {
    throw FramebufferError("framebuffer " + std::string(what) + " " + std::to_string(value) +
                           " is outside [1, " + std::to_string(kMaxFramebufferSide) + "]");
  }
}
}  // namespace

Framebuffer::Framebuffer(const FramebufferDesc& desc) : width_(desc.width), height_(desc.height) {
  checkSide("width", desc.width);
  checkSide("height", desc.height);
  if (desc.colorTargets < 0 || desc.colorTargets > kMaxColorTargets) {
    throw FramebufferError("framebuffer color target count " + std::to_string(desc.colorTargets) +
                           " is outside [0, " + std::to_string(kMaxColorTargets) + "]");
  }
  const size_t pixels = size_t(width_) * size_t(height_);
  color_.resize(size_t(desc.colorTargets));
  for (auto& plane : color_) plane.assign(pixels, glm::vec4(0.0f));
  if (desc.depth) depth_.assign(pixels, 1.0f);
  if (desc.stencil) stencil_.assign(pixels, 0);
}

// Each buffer cleared row by row with what applies to it decided once, not
// per row; cloned, so the fills store whole AVX2 vectors (a depth tile's
// rows were 60 instructions of checks to 16 of stores).
SL_SIMD_CLONES
void clearPixels(Framebuffer& target, const ClearValues& values, int x0, int y0, int x1, int y1) {
  if (x1 <= x0) return;
  const size_t width = size_t(x1 - x0);
  if (values.clearColor) {
    const bool wholeColor = values.colorMask[0] && values.colorMask[1] && values.colorMask[2] && values.colorMask[3];
    for (int t = 0; t < target.colorTargetCount(); ++t) {
      glm::vec4* plane = target.color(t).data();
      for (int y = y0; y < y1; ++y) {
        glm::vec4* row = plane + target.pixelIndex(x0, y);
        if (wholeColor) {
          std::fill(row, row + width, values.color);
          continue;
        }
        for (size_t i = 0; i < width; ++i)
          for (int c = 0; c < 4; ++c)
            if (values.colorMask[c]) row[i][c] = values.color[c];
      }
    }
  }
  if (values.clearDepth && values.depthWriteMask && target.hasDepth()) {
    const float depth = std::clamp(values.depth, 0.0f, 1.0f);
    float* plane = target.depth().data();
    for (int y = y0; y < y1; ++y) std::fill_n(plane + target.pixelIndex(x0, y), width, depth);
  }
  if (values.clearStencil && target.hasStencil()) {
    const uint8_t kept = uint8_t(~values.stencilWriteMask), written = uint8_t(values.stencil & values.stencilWriteMask);
    uint8_t* plane = target.stencil().data();
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = plane + target.pixelIndex(x0, y);
      for (size_t i = 0; i < width; ++i) row[i] = uint8_t((row[i] & kept) | written);
    }
  }
}

}  // namespace sl::raster
