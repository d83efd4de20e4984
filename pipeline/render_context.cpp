#include "pipeline/render_context.h"

namespace sl {

raster::Framebuffer& FramebufferPool::get(std::string_view role, const raster::FramebufferDesc& desc) {
  const std::string key = prefix_ + std::string(role);
  auto it = entries_.find(key);
  if (it == entries_.end()) it = entries_.emplace(key, Entry{}).first;
  Entry& entry = it->second;
  const raster::FramebufferDesc& old = entry.desc;
  const bool same = entry.framebuffer && old.width == desc.width && old.height == desc.height &&
                    old.colorTargets == desc.colorTargets && old.depth == desc.depth && old.stencil == desc.stencil;
  if (!same) {
    entry.framebuffer.reset();  // free the old planes before allocating new ones
    entry.framebuffer = std::make_unique<raster::Framebuffer>(desc);
    entry.desc = desc;
  }
  return *entry.framebuffer;
}

}  // namespace sl
