// pcf: the filter's weights in closed form on hand-made maps, its fixed
// Poisson disk, and on the default scene: fractions in [0, 1], exactly the
// hard shadow map wherever the kernel sees one state, determinism, refusals.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/errors.h"
#include "pipeline/report/classify.h"
#include "pipeline/truth/ground_truth.h"
#include "techniques/pcf.h"
#include "technique_test_util.h"

namespace sl {
namespace {

// Float sums of up to 4 x 49 weights: how far a closed form may be from the filter.
constexpr float kWeightTolerance = 1e-5f;

const Technique& pcf() { return *findTechnique("pcf"); }

PcfFilter filterOf(const std::vector<std::string>& assignments) { return pcfFilterFrom(pcf().parse(assignments)); }

// A 16 x 16 map at depth 1 (nothing) but where shadowed(x, y) holds: there
// depth 0.2, caster 7. The receiver is at depth 0.5.
constexpr int kMapSide = 16;
constexpr float kReceiverDepth = 0.5f;
template <typename Shadowed>
LightDepthMap handMadeMap(Shadowed shadowed) {
  LightDepthMap map;
  map.size = kMapSide;
  for (int y = 0; y < kMapSide; ++y)
    for (int x = 0; x < kMapSide; ++x) {
      map.depth.push_back(shadowed(x, y) ? 0.2f : 1.0f);
      map.caster.push_back(shadowed(x, y) ? 7 : -1);
    }
  return map;
}

// Lit fraction of one GL LINEAR comparison across a step whose shadowed
// texels are those left of column `edge`: with texel centres at c + 0.5,
// the lit weight is the linear ramp clamp(x - (edge - 0.5), 0, 1).
float litRamp(float x, int edge) { return std::clamp(x - (float(edge) - 0.5f), 0.0f, 1.0f); }

// The grid's closed form across that step: the mean of the ramp over the
// kernel's whole-texel offsets.
float gridAcrossStep(float x, int edge, int kernel) {
  float sum = 0.0f;
  for (int o = -(kernel - 1) / 2; o <= (kernel - 1) / 2; ++o) sum += litRamp(x + float(o), edge);
  return sum / float(kernel);
}

TEST(Pcf, GridTapsAreBilinearComparisonsInClosedForm) {
  const int edge = 8;
  const LightDepthMap step = handMadeMap([&](int x, int) { return x < edge; });
  for (int kernel : {1, 3, 5, 7}) {
    const PcfFilter filter = filterOf({"kernel=" + std::to_string(kernel)});
    ASSERT_EQ(filter.offsetsTexels.size(), size_t(kernel * kernel));
    for (float x = 2.0f; x <= 14.0f; x += 0.05f) {
      const ShadowSample sample = pcfSample(step, {x, 8.3f, kReceiverDepth}, filter);
      EXPECT_NEAR(sample.visibility, gridAcrossStep(x, edge, kernel), kWeightTolerance) << kernel << " " << x;
    }
  }
  // Two dimensions: a shadowed quadrant (x < 8 and y < 8). The weights are
  // separable, so the shadowed weight is the product of the two axes'.
  const LightDepthMap corner = handMadeMap([&](int x, int y) { return x < edge && y < edge; });
  const PcfFilter three = filterOf({"kernel=3"});
  for (float x = 5.0f; x <= 11.0f; x += 0.25f)
    for (float y = 5.0f; y <= 11.0f; y += 0.35f) {
      const float shadowed = (1.0f - gridAcrossStep(x, edge, 3)) * (1.0f - gridAcrossStep(y, edge, 3));
      EXPECT_NEAR(pcfSample(corner, {x, y, kReceiverDepth}, three).visibility, 1.0f - shadowed, kWeightTolerance)
          << x << " " << y;
    }
}

// kernel=1 with grid taps is one GL LINEAR comparison: at a texel centre it
// is that texel's result, halfway between two centres the mean of both.
TEST(Pcf, KernelOneIsOneLinearComparison) {
  const LightDepthMap step = handMadeMap([](int x, int) { return x < 8; });
  const PcfFilter one = filterOf({"kernel=1"});
  EXPECT_EQ(pcfSample(step, {7.5f, 3.5f, kReceiverDepth}, one).visibility, 0.0f);
  EXPECT_EQ(pcfSample(step, {8.5f, 3.5f, kReceiverDepth}, one).visibility, 1.0f);
  EXPECT_NEAR(pcfSample(step, {8.0f, 3.5f, kReceiverDepth}, one).visibility, 0.5f, kWeightTolerance);
  EXPECT_NEAR(pcfSample(step, {7.75f, 3.1f, kReceiverDepth}, one).visibility, 0.25f, kWeightTolerance);
  // Beyond the map's edge: CLAMP_TO_EDGE, the edge texels' results.
  EXPECT_EQ(pcfSample(step, {0.1f, 0.2f, kReceiverDepth}, one).visibility, 0.0f);
  EXPECT_EQ(pcfSample(step, {15.9f, 15.8f, kReceiverDepth}, one).visibility, 1.0f);
}

TEST(Pcf, ReportsTheCasterOfAnOccludingComparison) {
  const LightDepthMap step = handMadeMap([](int x, int) { return x < 8; });
  const PcfFilter three = filterOf({"kernel=3"});
  EXPECT_EQ(pcfSample(step, {8.2f, 4.0f, kReceiverDepth}, three).caster, 7);  // partly shadowed
  EXPECT_EQ(pcfSample(step, {3.0f, 4.0f, kReceiverDepth}, three).caster, 7);  // fully
  EXPECT_EQ(pcfSample(step, {12.0f, 4.0f, kReceiverDepth}, three).caster, -1);
}

// The run form (a shader's many fragments at once) gives pcfSample's bits:
// against the caster-tracking loop on the same map with casters, and
// against runs of one, for runs longer than its chunk of 64.
TEST(Pcf, RunGivesPcfSampleBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), coordinate(-2.0f, float(kMapSide) + 2.0f);
  LightDepthMap withCasters;
  withCasters.size = kMapSide;
  for (int i = 0; i < kMapSide * kMapSide; ++i) {
    withCasters.depth.push_back(unit(rng));
    withCasters.caster.push_back(i % 5);
  }
  LightDepthMap withoutCasters = withCasters;
  withoutCasters.caster.clear();
  constexpr int kPoints = 300;
  std::vector<float> x, y, depth;
  for (int i = 0; i < kPoints; ++i) {
    x.push_back(coordinate(rng));
    // Whole and half texels too, where floor and the weights are exact.
    y.push_back(i % 10 == 0 ? float(i % kMapSide) + 0.5f * float(i % 3) : coordinate(rng));
    depth.push_back(unit(rng));
  }
  for (const auto& assignments : std::vector<std::vector<std::string>>{
           {"kernel=1"}, {"kernel=3"}, {"kernel=7"}, {"taps=poisson", "kernel=5", "samples=16"}}) {
    const PcfFilter filter = filterOf(assignments);
    std::vector<float> run(kPoints, -1.0f);
    pcfVisibilityRun(withoutCasters, filter, kPoints, x.data(), y.data(), depth.data(), run.data());
    int partial = 0;
    for (int i = 0; i < kPoints; ++i) {
      const MapPoint point{x[size_t(i)], y[size_t(i)], depth[size_t(i)]};
      const float tracked = pcfSample(withCasters, point, filter).visibility;
      const float single = pcfSample(withoutCasters, point, filter).visibility;
      EXPECT_EQ(std::memcmp(&run[size_t(i)], &tracked, sizeof(float)), 0) << assignments[0] << " point " << i;
      EXPECT_EQ(std::memcmp(&run[size_t(i)], &single, sizeof(float)), 0) << assignments[0] << " point " << i;
      partial += tracked > 0.0f && tracked < 1.0f;
    }
    EXPECT_GT(partial, kPoints / 4) << assignments[0];  // the comparisons disagree at many points
  }
}

// One GL LINEAR depth comparison written out from the spec (GL 4.5 §8.14.2
// and §8.23.1), independent of techniques/pcf.cpp: the 2 x 2 texels around
// (x, y) - 0.5 clamped to the edge, each 1 where depth <= texel, weighted by
// the fractional position.
float glLinearComparison(const LightDepthMap& map, float x, float y, float depth) {
  const float u = x - 0.5f, v = y - 0.5f;
  const float floorU = std::floor(u), floorV = std::floor(v);
  const int i0 = int(floorU), j0 = int(floorV);
  const float alpha = u - floorU, beta = v - floorV;
  auto result = [&](int i, int j) {
    const int ci = std::clamp(i, 0, map.size - 1), cj = std::clamp(j, 0, map.size - 1);
    return depth <= map.depthAt(ci, cj) ? 1.0f : 0.0f;
  };
  return (1 - alpha) * (1 - beta) * result(i0, j0) + alpha * (1 - beta) * result(i0 + 1, j0) +
         (1 - alpha) * beta * result(i0, j0 + 1) + alpha * beta * result(i0 + 1, j0 + 1);
}

// The run form on a random map against that formula, averaged over the
// filter's taps: every point partly inside, outside and on the map's edges.
TEST(Pcf, RunIsTheMeanOfGlLinearComparisons) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), coordinate(-3.0f, float(kMapSide) + 3.0f);
  LightDepthMap map;
  map.size = kMapSide;
  for (int i = 0; i < kMapSide * kMapSide; ++i) map.depth.push_back(unit(rng));
  constexpr int kPoints = 500;
  std::vector<float> x, y, depth;
  for (int i = 0; i < kPoints; ++i) {
    x.push_back(coordinate(rng));
    y.push_back(coordinate(rng));
    depth.push_back(unit(rng));
  }
  for (const auto& assignments : std::vector<std::vector<std::string>>{
           {"kernel=1"}, {"kernel=3"}, {"kernel=5"}, {"taps=poisson", "kernel=7", "samples=24"}}) {
    const PcfFilter filter = filterOf(assignments);
    std::vector<float> run(kPoints, -1.0f);
    pcfVisibilityRun(map, filter, kPoints, x.data(), y.data(), depth.data(), run.data());
    int partial = 0;
    for (int i = 0; i < kPoints; ++i) {
      float sum = 0.0f;
      for (const glm::vec2& offset : filter.offsetsTexels)
        sum += glLinearComparison(map, x[size_t(i)] + offset.x, y[size_t(i)] + offset.y, depth[size_t(i)]);
      const float expected = sum / float(filter.offsetsTexels.size());
      EXPECT_NEAR(run[size_t(i)], expected, kWeightTolerance) << assignments[0] << " point " << i;
      partial += expected > 0.0f && expected < 1.0f;
    }
    EXPECT_GT(partial, kPoints / 4) << assignments[0];
  }
}

TEST(Pcf, PoissonDiskIsFixedInsideTheDiskAndSpread) {
  const std::vector<glm::vec2> disk = poissonDisk(16);
  ASSERT_EQ(disk.size(), 16u);
  EXPECT_EQ(disk, poissonDisk(16));  // fixed seed
  EXPECT_EQ(disk[0], glm::vec2(0.0f));
  // Fewer samples are a prefix of more: the generator's stream is the same.
  const std::vector<glm::vec2> eight = poissonDisk(8);
  EXPECT_TRUE(std::equal(eight.begin(), eight.end(), disk.begin()));
  float nearest = 2.0f;
  for (size_t i = 0; i < disk.size(); ++i) {
    EXPECT_LE(glm::length(disk[i]), 1.0f);
    for (size_t j = 0; j < i; ++j) nearest = std::min(nearest, glm::distance(disk[i], disk[j]));
  }
  // 16 points packed as tightly as possible in the unit disk are 0.56 apart
  // at best; best-candidate keeps more than half of that.
  EXPECT_GT(nearest, 0.28f);
  // Scaled to kernel / 2 texels.
  for (const glm::vec2& offset : filterOf({"taps=poisson", "kernel=5", "samples=16"}).offsetsTexels)
    EXPECT_LE(glm::length(offset), 2.5f + 1e-6f);
}

struct SceneRenders {
  Scene scene;
  FrameRequest request;
  Frame hard;
  truth::TruthFrame truth;
};

// The default scene with shadow-map's nearest-texel result and the truth.
// `assignments` (biases, size) go to both techniques.
SceneRenders defaultSceneRenders(const std::vector<std::string>& assignments) {
  SceneRenders r;
  r.scene = makeDefaultScene();
  addDefaultViewAndLights(r.scene);
  r.request = test::smallRequest(r.scene, 160, 100);
  const Technique& shadowMap = *findTechnique("shadow-map");
  RenderContext context({2, 32});
  r.hard = shadowMap.render(context, r.request, shadowMap.parse(assignments));
  r.truth = truth::GroundTruth(r.scene).compute(r.hard, r.request.camera, r.request.lights, {});
  return r;
}

// The comparison every texel a filter of `reach` texels (grid: (kernel-1)/2,
// Poisson: kernel/2) can touch around the point gives, if they all agree:
// texel columns floor(x - 0.5 - reach) to floor(x - 0.5 + reach) + 1,
// clamped to the map, likewise rows.
std::optional<bool> footprintLit(const LightDepthMap& map, const MapPoint& point, float reach) {
  const auto first = [&](float c) { return std::clamp(int(std::floor(c - 0.5f - reach)), 0, map.size - 1); };
  const auto last = [&](float c) { return std::clamp(int(std::floor(c - 0.5f + reach)) + 1, 0, map.size - 1); };
  const bool lit = point.depth <= map.depthAt(first(point.x), first(point.y));
  for (int ty = first(point.y); ty <= last(point.y); ++ty)
    for (int tx = first(point.x); tx <= last(point.x); ++tx)
      if ((point.depth <= map.depthAt(tx, ty)) != lit) return std::nullopt;
  return lit;
}

// The kernel compares the receiver with texel centres up to reach + 1 texels
// away per axis (reach: (kernel-1)/2 for the grid, kernel/2 for Poisson);
// on a plane of depth slope m per texel those lie up to 2 (reach + 1) m
// nearer the light. A slope bias that large keeps every comparison of a lit
// plane lit: here for kernel=7, 2 (3 + 1). With shadow-map's 1.5 a 3-texel
// grid already darkens the ground under grazing lamp light (README figures).
constexpr float kFootprintSlopeBias = 8.0f;

// Wherever every comparison the kernel makes agrees, the filtered value is
// exactly the hard shadow map's 0 or 1. The slope bias covers the widest
// footprint below (see kFootprintSlopeBias), so that lit planes are such
// places; with shadow-map's 1.5 almost no lit pixel is one for kernel=7.
TEST(Pcf, ExactlyTheHardMapWhereEveryComparisonAgrees) {
  const std::vector<std::string> size = {"size=1024", "slope_bias=" + std::to_string(kFootprintSlopeBias)};
  const SceneRenders r = defaultSceneRenders(size);
  const size_t lights = r.request.lights.size();
  RenderContext context({2, 32});
  const std::vector<DrawItem> items = makeDrawList(r.scene);
  const DepthBias bias = depthBiasFrom(pcf().parse(size));
  for (const std::vector<std::string>& setting : std::vector<std::vector<std::string>>{
           {"kernel=3"}, {"kernel=7"}, {"kernel=5", "taps=poisson", "samples=16"}}) {
    std::vector<std::string> assignments = setting;
    assignments.insert(assignments.end(), size.begin(), size.end());
    const ParameterSet parameters = pcf().parse(assignments);
    const PcfFilter filter = pcfFilterFrom(parameters);
    const float reach = filter.taps == PcfFilter::Taps::Grid ? float(filter.kernel - 1) / 2 : float(filter.kernel) / 2;
    const Frame soft = pcf().render(context, r.request, parameters);
    int64_t fractional = 0;
    for (float v : soft.visibility) {
      ASSERT_GE(v, 0.0f);
      ASSERT_LE(v, 1.0f);
      fractional += v > 0.0f && v < 1.0f;
    }
    EXPECT_GT(fractional, 100) << setting[0];  // the edges are soft
    for (size_t l = 0; l < lights; ++l) {
      // The map pcf read, drawn again.
      const Light& light = r.request.lights[l];
      LightDepthMap map;
      renderLightDepthMap(context, items, fitLightView(r.scene, light, 1024), 1024, lightPassState(bias), false, map);
      int64_t lit = 0, shadowed = 0;
      for (size_t p = 0; p < size_t(soft.width) * size_t(soft.height); ++p) {
        if (soft.position[p].w <= 0.0f) continue;
        const std::optional<MapPoint> point =
            receiverInMap(light, map, glm::vec3(soft.position[p]), glm::vec3(soft.normal[p]), bias);
        const std::optional<bool> agreed = point ? footprintLit(map, *point, reach) : std::nullopt;
        if (!agreed) continue;
        ASSERT_EQ(soft.visibility[p * lights + l], *agreed ? 1.0f : 0.0f) << setting[0] << " pixel " << p;
        ASSERT_EQ(soft.visibility[p * lights + l], r.hard.visibility[p * lights + l]) << setting[0] << " pixel " << p;
        (*agreed ? lit : shadowed) += 1;
      }
      // Open surfaces, and the inside of shadows.
      EXPECT_GT(lit, 4000) << setting[0] << " light " << l;
      EXPECT_GT(shadowed, 50) << setting[0] << " light " << l;
    }
  }
}

// The same on open ground, judged without the map: ground pixels whose
// truth has one state over a window wider than a 3-texel kernel's footprint
// (lamp: 7 x 7, its 83-degree frustum has texels of about 0.13 against 0.12
// to 0.2 per pixel on the ground; sun: 3 x 3, texels of 0.03), where the
// hard map agrees with the truth over the window.
TEST(Pcf, OpenGroundAndDeepShadowEqualTheHardMap) {
  const int kernel = 3;
  const std::vector<std::string> biases = {"size=1024", "slope_bias=" + std::to_string(kFootprintSlopeBias)};
  const SceneRenders r = defaultSceneRenders(biases);
  const size_t lights = r.request.lights.size();
  const int32_t ground = int32_t(r.scene.findMesh("ground") - r.scene.meshes.data());
  RenderContext context({2, 32});
  std::vector<std::string> assignments = biases;
  assignments.push_back("kernel=" + std::to_string(kernel));
  const Frame soft = pcf().render(context, r.request, pcf().parse(assignments));
  const Frame& f = r.hard;
  for (size_t l = 0; l < lights; ++l) {
    const int radius = r.request.lights[l].type == Light::Type::Directional ? 1 : 3;
    int64_t lit = 0, shadowed = 0;
    for (int y = radius; y < f.height - radius; ++y)
      for (int x = radius; x < f.width - radius; ++x) {
        const size_t p = size_t(y) * size_t(f.width) + size_t(x);
        const float state = r.truth.visibility[p * lights + l];
        bool uniform = true;
        for (int dy = -radius; dy <= radius && uniform; ++dy)
          for (int dx = -radius; dx <= radius && uniform; ++dx) {
            const size_t q = size_t(y + dy) * size_t(f.width) + size_t(x + dx);
            uniform = f.meshId[q] == ground && r.truth.visibility[q * lights + l] == state &&
                      f.visibility[q * lights + l] == state;
          }
        if (!uniform) continue;
        ASSERT_EQ(soft.visibility[p * lights + l], state) << "light " << l << " pixel " << p;
        (state == 1.0f ? lit : shadowed) += 1;
      }
    EXPECT_GT(lit, 2000) << "light " << l;
    EXPECT_GT(shadowed, 20) << "light " << l;
  }
}

// Wherever the one-tap filter is 0 or 1 its four comparisons agree, and the
// nearest texel is one of them: the hard shadow map's result.
TEST(Pcf, KernelOneDiffersFromTheHardMapOnlyWhereItIsFractional) {
  const SceneRenders r = defaultSceneRenders({"size=1024"});
  RenderContext context({2, 32});
  const Frame one = pcf().render(context, r.request, pcf().parse({"kernel=1", "size=1024"}));
  int64_t fractional = 0;
  for (size_t i = 0; i < one.visibility.size(); ++i) {
    const float v = one.visibility[i];
    if (v == 0.0f || v == 1.0f) {
      ASSERT_EQ(v, r.hard.visibility[i]) << i;
    } else {
      ++fractional;
    }
  }
  EXPECT_GT(fractional, 0);
  EXPECT_LT(fractional, int64_t(one.visibility.size() / 10));  // edges only
}

TEST(Pcf, IdenticalForOneAndThreeThreads) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  FrameRequest request = test::smallRequest(scene, 120, 80);
  request.recordShadowCasters = true;
  for (const char* taps : {"taps=grid", "taps=poisson"}) {
    RenderContext one({1, 64}), three({3, 16});
    const ParameterSet parameters = pcf().parse({"size=512", "kernel=5", taps});
    const Frame a = pcf().render(one, request, parameters), b = pcf().render(three, request, parameters);
    EXPECT_EQ(a.visibility, b.visibility) << taps;
    EXPECT_EQ(a.shadowCaster, b.shadowCaster) << taps;
    EXPECT_EQ(0, std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(glm::vec4))) << taps;
  }
}

TEST(Pcf, RefusesBadKernelsTapsAndSamples) {
  Scene scene = makeDefaultScene();
  addDefaultViewAndLights(scene);
  RenderContext context({1, 64});
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"kernel=2"}, {"kernel=0"}, {"kernel=17"}, {"kernel=3.5"}, {"kernel=-1"}, {"kernel=three"},
           {"taps=box"}, {"taps="}, {"taps=poisson", "samples=0"}, {"taps=poisson", "samples=65"},
           {"taps=poisson", "samples=2.5"}, {"size=8"}}) {
    EXPECT_THROW(pcf().render(context, test::smallRequest(scene, 16, 16), pcf().parse(bad)), InputError) << bad[0];
  }
}

}  // namespace
}  // namespace sl
