#include "techniques/pcf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "pipeline/errors.h"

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

// Sums of weighted comparisons, and the heaviest occluding one's caster
// (tracked only for a map that records casters: otherwise it stays -1).
struct Comparisons {
  float litWeight = 0.0f, totalWeight = 0.0f;
  float casterWeight = 0.0f;
  int32_t caster = -1;

  template <bool TrackCaster>
  void add(const LightDepthMap& map, int tx, int ty, float weight, float depth) {
    // CLAMP_TO_EDGE.
    tx = std::clamp(tx, 0, map.size - 1);
    ty = std::clamp(ty, 0, map.size - 1);
    totalWeight += weight;
    const bool lit = depth <= map.depthAt(tx, ty);
    // Adding +0 for an occluded tap leaves the sum's bits as skipping it
    // would (the sum starts at +0 and weights are never negative), without a
    // branch that mispredicts along every shadow edge.
    litWeight += lit ? weight : 0.0f;
    if constexpr (TrackCaster) {
      if (!lit && weight > casterWeight) {
        casterWeight = weight;
        caster = map.casterAt(tx, ty);
      }
    }
  }
};

// One GL LINEAR depth comparison at continuous texel coordinates (x, y).
template <bool TrackCaster>
void addBilinearTap(const LightDepthMap& map, float x, float y, float depth, Comparisons& sums) {
  const float u = x - 0.5f, v = y - 0.5f;
  const float i0 = std::floor(u), j0 = std::floor(v);
  const float a = u - i0, b = v - j0;
  const int i = int(i0), j = int(j0);
  sums.add<TrackCaster>(map, i, j, (1.0f - a) * (1.0f - b), depth);
  sums.add<TrackCaster>(map, i + 1, j, a * (1.0f - b), depth);
  sums.add<TrackCaster>(map, i, j + 1, (1.0f - a) * b, depth);
  sums.add<TrackCaster>(map, i + 1, j + 1, a * b, depth);
}

template <bool TrackCaster>
Comparisons compareTaps(const LightDepthMap& map, const MapPoint& point, const PcfFilter& filter) {
  Comparisons sums;
  for (const glm::vec2& offset : filter.offsetsTexels)
    addBilinearTap<TrackCaster>(map, point.x + offset.x, point.y + offset.y, point.depth, sums);
  return sums;
}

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
  const Comparisons sums =
      map.caster.empty() ? compareTaps<false>(map, point, filter) : compareTaps<true>(map, point, filter);
  // Same summation order for both sums: all lit gives exactly 1, none 0,
  // and the ratio never exceeds 1 (rounded sums are monotone).
  const float visibility = sums.totalWeight > 0.0f ? sums.litWeight / sums.totalWeight : 1.0f;
  return {visibility, sums.caster};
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
