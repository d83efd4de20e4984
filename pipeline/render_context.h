// What a technique renders with: the rasterizer (device and worker pool) and
// a pool of framebuffers kept from one frame to the next.
//
// Reusing framebuffer memory matters: on this project's machines the page
// faults of a fresh 1920x1080 G-buffer cost more than drawing into it.
#pragma once

#include <any>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "pipeline/frame.h"
#include "raster/rasterizer.h"

namespace sl {

class FramebufferPool {
 public:
  // The framebuffer kept under `role`, made anew only when the description
  // differs from last time. Its contents are whatever the last user left:
  // clear it before drawing.
  raster::Framebuffer& get(std::string_view role, const raster::FramebufferDesc& desc);
  // Until set back, every role asked for is prefixed by `prefix`: a
  // technique's sub-renders at another size (a cube map's faces) then keep
  // framebuffers of their own instead of reallocating the caller's on every
  // frame. Returns the previous prefix ("" by default).
  std::string setRolePrefix(std::string prefix) {
    std::swap(prefix, prefix_);
    return prefix;
  }

 private:
  std::string prefix_;
  struct Entry {
    raster::FramebufferDesc desc;
    std::unique_ptr<raster::Framebuffer> framebuffer;
  };
  std::map<std::string, Entry, std::less<>> entries_;
};

struct RenderContext {
  explicit RenderContext(const raster::RasterConfig& config = {}) : rasterizer(config) {}
  raster::Rasterizer rasterizer;
  FramebufferPool framebuffers;

  // A value a technique keeps under `role` from one frame to the next (a
  // reflection's view of the scene as a Frame, a light's depth maps): as
  // with the framebuffers, fresh memory's page faults cost more than filling
  // it. Default-constructed the first time, then whatever the last user
  // left. A role holds one type (another throws std::bad_any_cast).
  template <typename T>
  T& scratch(std::string_view role) {
    auto it = scratch_.find(role);
    if (it == scratch_.end()) it = scratch_.emplace(std::string(role), std::make_any<T>()).first;
    return std::any_cast<T&>(it->second);
  }

 private:
  std::map<std::string, std::any, std::less<>> scratch_;
};

}  // namespace sl
