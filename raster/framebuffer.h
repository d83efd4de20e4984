// Framebuffer planes: linear float color targets, float32 depth, uint8 stencil.
//
// All planes are stored row-major with row 0 at the top (conventions.h).
// Color is accumulated in linear float; conversion to 8-bit sRGB happens only
// on output (pipeline/image_io), so blending is done in linear space.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/conventions.h"

namespace sl::raster {

struct FramebufferError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct FramebufferDesc {
  int width = 0;
  int height = 0;
  int colorTargets = 1;  // 0 for depth/stencil-only passes (shadow maps)
  bool depth = true;
  bool stencil = true;
};

class Framebuffer {
 public:
  // Throws FramebufferError for sizes outside [1, kMaxFramebufferSide] or a
  // color target count outside [0, kMaxColorTargets].
  explicit Framebuffer(const FramebufferDesc& desc);

  int width() const { return width_; }
  int height() const { return height_; }
  int colorTargetCount() const { return static_cast<int>(color_.size()); }
  bool hasDepth() const { return !depth_.empty(); }
  bool hasStencil() const { return !stencil_.empty(); }
  size_t pixelIndex(int x, int y) const { return size_t(y) * size_t(width_) + size_t(x); }

  std::vector<glm::vec4>& color(int target) { return color_.at(target); }
  const std::vector<glm::vec4>& color(int target) const { return color_.at(target); }
  std::vector<float>& depth() { return depth_; }
  const std::vector<float>& depth() const { return depth_; }
  std::vector<uint8_t>& stencil() { return stencil_; }
  const std::vector<uint8_t>& stencil() const { return stencil_; }

 private:
  int width_, height_;
  std::vector<std::vector<glm::vec4>> color_;
  std::vector<float> depth_;
  std::vector<uint8_t> stencil_;
};

// glClear values and which buffers to clear. As in GL (§17.4.3) the color
// write mask and the stencil write mask apply to clears; the depth write mask
// is honoured too.
struct ClearValues {
  bool clearColor = true;
  bool clearDepth = true;
  bool clearStencil = true;
  glm::vec4 color{0.0f};  // glClearColor
  float depth = 1.0f;     // glClearDepth, clamped to [0, 1]
  uint8_t stencil = 0;    // glClearStencil
  uint8_t stencilWriteMask = 0xFF;
  bool depthWriteMask = true;
  bool colorMask[4] = {true, true, true, true};
};

// glClear of the pixels [x0, x1) x [y0, y1): the whole framebuffer's clear
// done one rectangle at a time (the rasterizer clears each tile as it draws
// it, while the tile is in cache).
void clearPixels(Framebuffer& target, const ClearValues& values, int x0, int y0, int x1, int y1);

}  // namespace sl::raster
