// Stage 1: vertex processing. Every vertex of a draw is shaded exactly once,
// into a post-transform buffer indexed like the draw's vertices, so indexed
// meshes pay one shader call per vertex, not per triangle corner.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "raster/rasterizer.h"

namespace sl::raster {

// Shades vertices ids[k] of `call` into out[k], in order.
void shadeVertices(const DrawCall& call, const uint32_t* ids, std::span<VertexOut> out);

// The post-transform buffer of a draw: of each vertex, what the later
// stages read, at a stride of just those floats: the clip position, the
// clip distances when a user clip plane is on, and the draw's varyings.
// VertexOut has room for every clip distance and kMaxVaryings varyings
// (112 bytes): kept as is, the spheres' million-vertex depth pass wrote
// 59 MB a frame where it needs 8, and its vertices took 12 ms instead of 8.
class ShadedVertices {
 public:
  void reset(uint32_t count, bool clipDistances, int varyingCount);
  uint32_t size() const { return count_; }
  void store(uint32_t vertex, const VertexOut& v);
  // The vertex as the shader wrote it, the parts not kept as VertexOut's
  // defaults (which nothing reads: clip distances of disabled planes, and
  // varyings past the draw's count).
  void load(uint32_t vertex, VertexOut& v) const;
  const float* varyings(uint32_t vertex) const { return data_.data() + size_t(vertex) * stride_ + varyingOffset_; }

 private:
  std::vector<float> data_;
  uint32_t count_ = 0;
  size_t stride_ = 4, varyingOffset_ = 4, clipDistanceCount_ = 0, varyingCount_ = 0;
};

}  // namespace sl::raster
