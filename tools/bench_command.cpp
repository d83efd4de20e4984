// shadowlab bench: one pass, or a whole frame of a technique, K timed
// frames after a warm-up, one JSON line. A benchmark, never a test: the
// figures go to README, not to assertions.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "pipeline/passes.h"
#include "pipeline/report/metrics.h"
#include "raster/simd_dispatch.h"
#include "raster/worker_pool.h"
#include "tools/cli_common.h"
#include "tools/commands.h"
#include "techniques/unshadowed.h"

namespace sl::cli {

namespace {

// The compute bound beside the clear's memory bound: a fixed amount of
// vectorisable float arithmetic on data that stays in L1, split over the
// workers. Its 2-thread speedup is what this machine gives compute-bound
// code at the time of the run, the ceiling for the rasterizer's own (on a
// VM whose second vCPU may be shared, it varies from run to run).
constexpr int kComputeItems = 256;
constexpr int kComputeFloats = 1024;
constexpr int kComputeRounds = 2000;
constexpr int kComputeOperationsPerUpdate = 4;  // v * 0.999 + 0.5 * min(v, 1)

SL_SIMD_CLONES
float computeItem(int item) {
  float values[kComputeFloats];
  for (int i = 0; i < kComputeFloats; ++i) values[i] = 1.0f + float((item * kComputeFloats + i) % 97) / 97.0f;
  for (int round = 0; round < kComputeRounds; ++round)
    for (float& v : values) v = v * 0.999f + 0.5f * std::min(v, 1.0f);
  float sum = 0.0f;
  for (float v : values) sum += v;
  return sum;
}

// Sums the items' results in a fixed order, so that the work cannot be
// optimised away and the checksum is the same for any thread count.
double computeBound(raster::Rasterizer& rasterizer) {
  std::vector<float> results(kComputeItems);
  rasterizer.parallelFor(kComputeItems, [&](int item) { results[size_t(item)] = computeItem(item); });
  double sum = 0.0;
  for (float r : results) sum += r;
  return sum;
}

struct BenchFlags {
  ViewFlags view;
  std::string pass = "depth";
  std::string technique;          // set: time technique->render instead of a pass
  std::vector<std::string> sets;  // its parameters, KEY=VALUE
  int frames = 10;
};

int runBench(const BenchFlags& flags) {
  if (flags.pass != "depth" && flags.pass != "lambert" && flags.pass != "clear" && flags.pass != "compute") {
    throw UsageError("--pass: unknown pass '" + flags.pass + "' (depth, lambert, clear or compute)");
  }
  if (flags.frames < 1 || flags.frames > 100000) throw UsageError("--frames must be in [1, 100000]");
  const Technique* technique = nullptr;
  ParameterSet parameters;
  if (!flags.technique.empty()) {
    technique = findTechnique(flags.technique);
    if (!technique) throw UsageError("unknown technique '" + flags.technique + "' (see 'shadowlab techniques')");
    parameters = technique->parse(flags.sets);
  } else if (!flags.sets.empty()) {
    throw UsageError("--set needs --technique");
  }
  Scene scene = loadScene(flags.view);
  if (technique) technique->prepareScene(scene, parameters);
  const FrameRequest request = makeRequest(scene, flags.view);
  RenderContext context({flags.view.threads, raster::kDefaultTileSize});
  raster::Rasterizer& rasterizer = context.rasterizer;
  Frame frame;
  const std::vector<DrawItem> items = makeDrawList(scene);
  const glm::mat4 clipFromWorld = cameraClipFromWorld(request);

  // The depth pass is drawn as a shadow map is: depth only, LESS, writes on.
  raster::RenderState depthState;
  depthState.depth.testEnabled = true;
  const UnshadowedTechnique lambert;
  double checksum = 0.0;
  auto runOnce = [&] {
    if (technique) {
      technique->render(context, request, parameters, frame);
    } else if (flags.pass == "depth" || flags.pass == "clear") {
      raster::Framebuffer& depthTarget = context.framebuffers.get("depth", {request.width, request.height, 0, true, false});
      rasterizer.queueClear(depthTarget, {});
      if (flags.pass == "depth") drawDepthOnly(rasterizer, depthTarget, items, clipFromWorld, depthState);
      rasterizer.finish();  // the clear alone, when no draw came
    } else if (flags.pass == "compute") {
      checksum = computeBound(rasterizer);
    } else {
      lambert.render(context, request, lambert.parse(), frame);
    }
  };
  runOnce();  // warm-up: page in buffers, start the workers
  rasterizer.resetStats();
  std::vector<double> ms;
  for (int i = 0; i < flags.frames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    runOnce();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  nlohmann::ordered_json line = {
      {"pass", technique ? "frame" : flags.pass},
      {"technique", technique ? technique->name() : ""},
      {"scene", flags.view.scenePath.empty() ? "default" : flags.view.scenePath},
      {"width", request.width},
      {"height", request.height},
      {"triangles", scene.triangleCount()},
      {"threads", flags.view.threads > 0 ? flags.view.threads : raster::availableCores()},
      {"frames", flags.frames},
      {"median_ms", median},
      {"min_ms", sorted.front()},
      {"max_ms", sorted.back()},
  };
  // The work of one frame (the rasterizer's counters over the timed frames,
  // divided by their number), so that a sweep can give rates.
  const raster::RasterStats& stats = rasterizer.stats();
  const auto perFrame = [&](uint64_t total) { return total / uint64_t(flags.frames); };
  line["triangles_rasterized"] = perFrame(stats.trianglesRasterized);
  line["fragments_covered"] = perFrame(stats.fragmentsCovered);
  line["fragments_passed"] = perFrame(stats.fragmentsPassed);
  if (flags.pass == "compute") {  // (--technique excludes --pass)
    line["compute_flops"] = uint64_t(kComputeItems) * kComputeFloats * kComputeRounds * kComputeOperationsPerUpdate;
    line["compute_checksum"] = checksum;
  }
  // A technique with stencil passes: its fill, from one more frame, untimed
  // (counting every fragment costs a shader per fragment).
  if (technique) {
    FrameRequest recording = request;
    recording.recordStencilFill = true;
    technique->render(context, recording, parameters, frame);
    if (const std::optional<report::StencilFill> fill = report::stencilFillOf(frame.stencilFill))
      line["stencil_fill_per_pixel"] = fill->perPixel;
  }
  std::cout << line.dump() << "\n";
  printSceneNotes(scene);
  return 0;
}

}  // namespace

Run addBenchCommand(CLI::App& app) {
  auto flags = std::make_shared<BenchFlags>();
  CLI::App* command = app.add_subcommand(
      "bench", "time one pass, or a technique's whole frame, over K frames and print one JSON line");
  addViewFlags(*command, flags->view);
  CLI::Option* pass =
      command->add_option("--pass", flags->pass, "depth (depth-only, as a shadow map), lambert (the unshadowed camera pass), clear (a depth clear "
                          "alone: the memory bound) or compute (float arithmetic in L1 over the workers: the compute "
                          "bound)")
          ->capture_default_str();
  command->add_option("--technique", flags->technique,
                      "time a whole frame of this technique (see 'shadowlab techniques') instead of --pass")
      ->excludes(pass);
  command->add_option("--set", flags->sets, "technique parameter KEY=VALUE (repeatable)")->allow_extra_args(false);
  command->add_option("--frames", flags->frames, "timed frames after one warm-up")->capture_default_str();
  return [command, flags] { return command->parsed() ? runBench(*flags) : -1; };
}

}  // namespace sl::cli
