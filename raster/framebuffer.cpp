#include "raster/framebuffer.h"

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

}  // namespace sl::raster
