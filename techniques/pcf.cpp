#include "techniques/pcf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "pipeline/errors.h"
#include "raster/conventions.h"
#include "raster/simd_dispatch.h"

namespace sl {

namespace {

constexpr int kMaxKernel = 15, kMaxSamples = 64;
constexpr uint64_t kPoissonSeed = 1987;  // fixed (Reeves et al.'s year): the disk is part of the technique

// SplitMix64 (Steele, Lea and Flood 2014): a tiny generator whose output is
// the same everywhere, unlike the standard library's distributions.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [-1, 1), 24 bits.
  float symmetric() { return float(next() >> 40) * 0x1p-23f - 1.0f; }

 private:
  uint64_t state_;
};

int kernelParameter(const ParameterSet& parameters) {
  const float kernel = parameters.number("kernel");
  if (!(kernel >= 1 && kernel <= kMaxKernel) || kernel != std::floor(kernel) || int(kernel) % 2 == 0) {
    throw InputError("pcf: kernel must be an odd whole number of texels in [1, " + std::to_string(kMaxKernel) +
                     "], not '" + parameters.text("kernel") + "'");
  }
  return int(kernel);
}

int samplesParameter(const ParameterSet& parameters) {
  const float samples = parameters.number("samples");
  if (!(samples >= 1 && samples <= kMaxSamples) || samples != std::floor(samples)) {
    throw InputError("pcf: samples must be a whole number in [1, " + std::to_string(kMaxSamples) + "], not '" +
                     parameters.text("samples") + "'");
  }
  return int(samples);
}

// CLAMP_TO_EDGE: texel t of a map whose last texel is `last`. Written with
// values, not std::clamp: std::clamp returns a reference to one of its
// arguments, a load through a chosen pointer that GCC's data-reference
// analysis cannot vectorise, which left pcfVisibilityRun's loop scalar and
// branching.
int clampToEdge(int t, int last) { return t < 0 ? 0 : (t > last ? last : t); }

// The four texels of one GL LINEAR depth comparison at continuous texel
// coordinates (x, y), and their weights, in the order they are summed.
struct BilinearTap {
  int i[4], j[4];
  float weight[4];
};

BilinearTap bilinearTap(float x, float y) {
  const float u = x - 0.5f, v = y - 0.5f;
  const float i0 = std::floor(u), j0 = std::floor(v);
  const float a = u - i0, b = v - j0;
  const int i = int(i0), j = int(j0);
  return {{i, i + 1, i, i + 1}, {j, j, j + 1, j + 1}, {(1.0f - a) * (1.0f - b), a * (1.0f - b), (1.0f - a) * b, a * b}};
}

// Sums of weighted comparisons, and the heaviest occluding one's caster.
struct Comparisons {
  float litWeight = 0.0f, totalWeight = 0.0f;
  float casterWeight = 0.0f;
  int32_t caster = -1;
};

Comparisons compareTapsTrackingCasters(const LightDepthMap& map, const MapPoint& point, const PcfFilter& filter) {
  Comparisons sums;
  for (const glm::vec2& offset : filter.offsetsTexels) {
    const BilinearTap tap = bilinearTap(point.x + offset.x, point.y + offset.y);
    for (int c = 0; c < 4; ++c) {
      const int tx = clampToEdge(tap.i[c], map.size - 1), ty = clampToEdge(tap.j[c], map.size - 1);
      sums.totalWeight += tap.weight[c];
      const bool lit = point.depth <= map.depthAt(tx, ty);
      if (lit) {
        sums.litWeight += tap.weight[c];
      } else if (tap.weight[c] > sums.casterWeight) {
        sums.casterWeight = tap.weight[c];
        sums.caster = map.casterAt(tx, ty);
      }
    }
  }
  return sums;
}

// Same summation order for both sums: all lit gives exactly 1, none 0,
// and the ratio never exceeds 1 (rounded sums are monotone).
float visibilityOf(float litWeight, float totalWeight) { return totalWeight > 0.0f ? litWeight / totalWeight : 1.0f; }

}  // namespace

std::vector<glm::vec2> poissonDisk(int count) {
  std::vector<glm::vec2> points;
  if (count <= 0) return points;
  points.push_back(glm::vec2(0.0f));
  SplitMix64 random(kPoissonSeed);
  while (int(points.size()) < count) {
    // Best candidate (Mitchell 91): of many uniform points in the disk, the
    // one farthest from every point so far.
    glm::vec2 best(0.0f);
    float bestDistance2 = -1.0f;
    for (int c = 0, candidates = 16 * int(points.size()); c < candidates;) {
      const glm::vec2 candidate(random.symmetric(), random.symmetric());
      if (glm::dot(candidate, candidate) > 1.0f) continue;  // outside the disk: throw again
      ++c;
      float nearest2 = std::numeric_limits<float>::infinity();
      for (const glm::vec2& p : points) nearest2 = std::min(nearest2, glm::dot(candidate - p, candidate - p));
      if (nearest2 > bestDistance2) {
        bestDistance2 = nearest2;
        best = candidate;
      }
    }
    points.push_back(best);
  }
  return points;
}

PcfFilter pcfFilterFrom(const ParameterSet& parameters) {
  PcfFilter filter;
  filter.kernel = kernelParameter(parameters);
  const std::string taps = parameters.text("taps");
  if (taps == "grid") {
    // Whole-texel offsets -h..h in both axes, row by row.
    filter.taps = PcfFilter::Taps::Grid;
    const int h = (filter.kernel - 1) / 2;
    for (int dy = -h; dy <= h; ++dy)
      for (int dx = -h; dx <= h; ++dx) filter.offsetsTexels.push_back(glm::vec2(float(dx), float(dy)));
  } else if (taps == "poisson") {
    filter.taps = PcfFilter::Taps::Poisson;
    const float radius = 0.5f * float(filter.kernel);
    for (const glm::vec2& p : poissonDisk(samplesParameter(parameters))) filter.offsetsTexels.push_back(p * radius);
  } else {
    throw InputError("pcf: taps must be 'grid' or 'poisson', not '" + taps + "'");
  }
  return filter;
}

ShadowSample pcfSample(const LightDepthMap& map, const MapPoint& point, const PcfFilter& filter) {
  if (map.caster.empty()) {
    float visibility = 1.0f;
    pcfVisibilityRun(map, filter, 1, &point.x, &point.y, &point.depth, &visibility);
    return {visibility, -1};
  }
  const Comparisons sums = compareTapsTrackingCasters(map, point, filter);
  return {visibilityOf(sums.litWeight, sums.totalWeight), sums.caster};
}

SL_SIMD_CLONES
void pcfVisibilityRun(const LightDepthMap& map, const PcfFilter& filter, int count, const float* x, const float* y,
                      const float* depth, float* visibility) {
  // 32-bit texel indices, so that the loads vectorise as gathers.
  static_assert(int64_t(raster::kMaxFramebufferSide) * raster::kMaxFramebufferSide <= INT32_MAX);
  const float* __restrict texels = map.depth.data();
  const int size = map.size, last = map.size - 1;
  constexpr int kChunk = 64;
  float lit[kChunk], total[kChunk];
  for (int start = 0; start < count; start += kChunk) {
    const int n = std::min(kChunk, count - start);
    std::fill_n(lit, n, 0.0f);
    std::fill_n(total, n, 0.0f);
    const float *__restrict px = x + start, *__restrict py = y + start, *__restrict pd = depth + start;
    for (const glm::vec2& offset : filter.offsetsTexels) {
      const float offsetX = offset.x, offsetY = offset.y;
      for (int k = 0; k < n; ++k) {
        const BilinearTap tap = bilinearTap(px[k] + offsetX, py[k] + offsetY);
        for (int c = 0; c < 4; ++c) {
          const int texel = clampToEdge(tap.j[c], last) * size + clampToEdge(tap.i[c], last);
          total[k] += tap.weight[c];
          // Adding +0 for an occluded tap leaves the sum's bits as skipping
          // it would (the sum starts at +0 and weights are never negative),
          // without a branch that mispredicts along every shadow edge.
          lit[k] += pd[k] <= texels[texel] ? tap.weight[c] : 0.0f;
        }
      }
    }
    for (int k = 0; k < n; ++k) visibility[start + k] = visibilityOf(lit[k], total[k]);
  }
}

std::vector<TechniqueParameter> PcfTechnique::parameters() const {
  std::vector<TechniqueParameter> all = {{"size", "2048", "texels", "shadow map side"}};
  for (TechniqueParameter& p : depthBiasParameters()) all.push_back(std::move(p));
  all.push_back({"kernel", "3", "texels", "filter width: odd, 1 to 15"});
  all.push_back({"taps", "grid", "grid | poisson", "kernel x kernel grid, or a fixed Poisson disk of radius kernel/2"});
  all.push_back({"samples", "16", "taps", "Poisson taps, 1 to 64 (taps=poisson only)"});
  return all;
}

void PcfTechnique::render(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters,
                          Frame& frame) const {
  const PcfFilter filter = pcfFilterFrom(parameters);
  renderWithLightDepthMaps(
      context, request, mapSizeParameter(parameters, name()), depthBiasFrom(parameters),
      [&filter](const LightDepthMap& map, const MapPoint& point) { return pcfSample(map, point, filter); }, frame);
}

}  // namespace sl
