#include "raster/framebuffer.h"

#include <algorithm>
#include <string>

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

void clearPixels(Framebuffer& target, const ClearValues& values, int x0, int y0, int x1, int y1) {
  const float depth = std::clamp(values.depth, 0.0f, 1.0f);
  const bool wholeColor = values.colorMask[0] && values.colorMask[1] && values.colorMask[2] && values.colorMask[3];
  for (int y = y0; y < y1; ++y) {
    const size_t begin = target.pixelIndex(x0, y), end = target.pixelIndex(x1, y);
    if (values.clearColor) {
      for (int t = 0; t < target.colorTargetCount(); ++t) {
        glm::vec4* plane = target.color(t).data();
        if (wholeColor) {
          std::fill(plane + begin, plane + end, values.color);
          continue;
        }
        for (size_t i = begin; i < end; ++i)
          for (int c = 0; c < 4; ++c)
            if (values.colorMask[c]) plane[i][c] = values.color[c];
      }
    }
    if (values.clearDepth && values.depthWriteMask && target.hasDepth())
      std::fill(target.depth().data() + begin, target.depth().data() + end, depth);
    if (values.clearStencil && target.hasStencil()) {
      uint8_t* s = target.stencil().data();
      for (size_t i = begin; i < end; ++i)
        s[i] = uint8_t((s[i] & ~values.stencilWriteMask) | (values.stencil & values.stencilWriteMask));
    }
  }
}

}  // namespace sl::raster
