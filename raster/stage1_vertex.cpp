#include "raster/stage1_vertex.h"

#include <algorithm>
#include <cstring>

namespace sl::raster {

namespace {
// Each output starts as the defaults the shader may leave, copied from a
// constant: GCC 12 makes `v = VertexOut{}` a `rep stos`, whose start-up
// cost per 112-byte vertex was most of the shading loop's own time.
constexpr VertexOut kDefaults{};

// `count` floats, four at a time, the last four ending at the count (over
// the chunk before them): a loop of single floats took about 80
// instructions a vertex for the camera pass's 10 varyings.
void copyFloats(float* to, const float* from, size_t count) {
  if (count < 4) {
    for (size_t k = 0; k < count; ++k) to[k] = from[k];
    return;
  }
  for (size_t k = 0; k + 4 < count; k += 4) std::memcpy(to + k, from + k, 4 * sizeof(float));
  std::memcpy(to + count - 4, from + count - 4, 4 * sizeof(float));
}
}  // namespace

void shadeVertices(const DrawCall& call, const uint32_t* ids, std::span<VertexOut> out) {
  for (size_t k = 0; k < out.size(); ++k) {
    std::memcpy(&out[k], &kDefaults, sizeof(VertexOut));
    call.vertexShader(ids[k], out[k]);
  }
}

void ShadedVertices::reset(uint32_t count, bool clipDistances, int varyingCount) {
  count_ = count;
  clipDistanceCount_ = clipDistances ? size_t(kMaxClipPlanes) : 0;
  varyingCount_ = size_t(varyingCount);
  varyingOffset_ = 4 + clipDistanceCount_;
  stride_ = varyingOffset_ + varyingCount_;
  // Grown, never shrunk: a work slot serves draws of other strides from one
  // pass to the next, and resizing up again zero-filled its buffer every
  // frame (1.3 % of zdm2's camera pass). Every vertex read is written first.
  data_.resize(std::max(data_.size(), size_t(count) * stride_));
}

// copyFloats rather than memcpy's calls for sizes known only at run time.
void ShadedVertices::store(uint32_t vertex, const VertexOut& v) {
  float* p = data_.data() + size_t(vertex) * stride_;
  std::memcpy(p, &v.clip, sizeof v.clip);
  if (clipDistanceCount_) std::memcpy(p + 4, v.clipDistance.data(), sizeof v.clipDistance);
  copyFloats(p + varyingOffset_, v.varyings.data(), varyingCount_);
}

void ShadedVertices::load(uint32_t vertex, VertexOut& v) const {
  const float* p = data_.data() + size_t(vertex) * stride_;
  std::memcpy(&v, &kDefaults, sizeof v);
  std::memcpy(&v.clip, p, sizeof v.clip);
  if (clipDistanceCount_) std::memcpy(v.clipDistance.data(), p + 4, sizeof v.clipDistance);
  copyFloats(v.varyings.data(), p + varyingOffset_, varyingCount_);
}

}  // namespace sl::raster
