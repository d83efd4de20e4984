// shadowlab-peer: issue 8's side-by-side benchmark. The same workloads
// (peer_inputs.h: a 2048 x 2048 light depth pass, a camera pass with 2x2
// PCF, a z-fail stencil pass) drawn by shadowlab and by Mesa's llvmpipe
// through EGL, alternately, K times each after a warm-up; one JSON line per
// workload with both medians, their ratio and how far the buffers agree.
// A benchmark, never a test: the figures go to README (tools/llvmpipe_bench.sh).
// Exit 0 on success, 2 on bad input or a context that is not llvmpipe.
#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "raster/worker_pool.h"
#include "tools/peer/agreement.h"
#include "tools/peer/gl_peer.h"
#include "tools/peer/shadowlab_side.h"

namespace sl::peer {

namespace {

struct Flags {
  cli::ViewFlags view;
  std::string workload = "all";
  int frames = 7;
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double millisecondsOf(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// One warm-up each, then shadowlab and llvmpipe in turn, `frames` times:
// whatever else the machine does falls on both alike. The times of each
// side, and the median of the pairs' ratios (llvmpipe / shadowlab, each
// pair run back to back): a slow spell of the machine slows both runs of a
// pair, so this ratio moves less with it than the ratio of the medians.
struct Timings {
  double shadowlabMs, llvmpipeMs, pairedRatio;
};
Timings alternate(const std::function<void()>& shadowlab, const std::function<void()>& llvmpipe, int frames) {
  shadowlab();
  llvmpipe();
  std::vector<double> a, b, ratios;
  for (int i = 0; i < frames; ++i) {
    a.push_back(millisecondsOf(shadowlab));
    b.push_back(millisecondsOf(llvmpipe));
    ratios.push_back(b.back() / a.back());
  }
  return {median(a), median(b), median(ratios)};
}

std::vector<std::string> workloadsOf(const std::string& name) {
  if (name == "all") return {"depth", "camera", "stencil"};
  if (name == "depth" || name == "camera" || name == "stencil") return {name};
  throw cli::UsageError("--workload: unknown workload '" + name + "' (depth, camera, stencil or all)");
}

int run(const Flags& flags) {
  const std::vector<std::string> workloads = workloadsOf(flags.workload);
  if (flags.frames < 1 || flags.frames > 1000) throw cli::UsageError("--frames must be in [1, 1000]");
  if (flags.view.threads < 0 || flags.view.threads > 256) throw cli::UsageError("--threads must be in [0, 256]");
  const int threads = flags.view.threads > 0 ? flags.view.threads : raster::availableCores();
  const std::unique_ptr<Inputs> inputs = makeInputs(flags.view);
  ShadowlabSide shadowlab(*inputs, threads);
  GlPeer llvmpipe(*inputs, threads);

  bool mapDrawn = false;
  for (const std::string& workload : workloads) {
    Timings ms{};
    Planes a, b;
    const auto timed = [&](const std::function<void()>& shadowlabRun, const std::function<void()>& llvmpipeRun) {
      shadowlab.resetStats();
      ms = alternate(shadowlabRun, llvmpipeRun, flags.frames);
    };
    if (workload == "depth") {
      timed([&] { shadowlab.runDepth(); }, [&] { llvmpipe.runDepth(); });
      mapDrawn = true;
      a = shadowlab.depthPlanes();
      b = llvmpipe.depthPlanes();
    } else if (workload == "camera") {
      if (!mapDrawn) {  // each side samples its own map
        shadowlab.runDepth();
        llvmpipe.runDepth();
        mapDrawn = true;
      }
      shadowlab.prepareCamera();
      timed([&] { shadowlab.runCamera(); }, [&] { llvmpipe.runCamera(); });
      a = shadowlab.cameraPlanes();
      b = llvmpipe.cameraPlanes();
    } else {
      shadowlab.prepareStencil();
      llvmpipe.prepareStencil();
      timed([&] { shadowlab.runStencil(); }, [&] { llvmpipe.runStencil(); });
      a = shadowlab.stencilPlanes();
      b = llvmpipe.stencilPlanes();
    }
    nlohmann::ordered_json line = {
        {"scene", flags.view.scenePath},
        {"triangles", inputs->scene.triangleCount()},
        {"workload", workload},
        {"width", a.width},
        {"height", a.height},
        {"threads", threads},
        {"frames", flags.frames},
        {"shadowlab_ms", ms.shadowlabMs},
        {"llvmpipe_ms", ms.llvmpipeMs},
        {"ratio", ms.llvmpipeMs / ms.shadowlabMs},
        {"paired_ratio", ms.pairedRatio},
    };
    // shadowlab's work per run (the warm-up and every timed run did the same).
    const uint64_t runs = uint64_t(flags.frames) + 1;
    line["shadowlab_triangles_rasterized"] = shadowlab.stats().trianglesRasterized / runs;
    line["shadowlab_fragments"] = shadowlab.stats().fragmentsCovered / runs;
    if (workload == "stencil")
      line["volume_triangles"] = (inputs->volumes.sides.size() + inputs->volumes.caps.size()) / 3;
    line.update(agreementOf(a, b));
    line["gl_renderer"] = llvmpipe.renderer();
    line["gl_version"] = llvmpipe.version();
    std::cout << line.dump() << std::endl;
  }
  cli::printSceneNotes(inputs->scene);
  return 0;
}

}  // namespace

}  // namespace sl::peer

int main(int argc, char** argv) {
  sl::peer::Flags flags;
  flags.view.scenePath = "builtin:boxes";
  flags.view.width = 1920;
  flags.view.height = 1080;
  sl::cli::ViewFlags& view = flags.view;
  CLI::App app{"shadowlab-peer: shadowlab and Mesa's llvmpipe side by side on the same passes (issue 8)"};
  app.add_option("--scene", view.scenePath, "glTF 2.0 scene (.gltf or .glb), or builtin:NAME")->capture_default_str();
  app.add_option("--workload", flags.workload, "depth, camera, stencil or all")->capture_default_str();
  app.add_option("--threads", view.threads, "threads on both sides (LP_NUM_THREADS); 0 = one per core")
      ->capture_default_str();
  app.add_option("--frames", flags.frames, "timed runs of each side, alternating, after one warm-up")
      ->capture_default_str();
  app.add_option("--width", view.width, "camera pass width in pixels")->capture_default_str();
  app.add_option("--height", view.height, "camera pass height in pixels")->capture_default_str();
  app.add_option("--eye", view.eye, "camera position X,Y,Z (world units)");
  app.add_option("--target", view.target, "point the camera looks at X,Y,Z");
  app.add_option("--fov", view.fovDegrees, "vertical field of view in degrees");
  app.add_option("--near", view.nearPlane, "near plane distance (world units)");
  app.add_option("--far", view.farPlane, "far plane distance (world units; inf for infinite)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "shadowlab-peer: " << e.what() << " (see 'shadowlab-peer --help')\n";
    return 2;
  }
  try {
    return sl::peer::run(flags);
  } catch (const std::bad_alloc&) {
    std::cerr << "shadowlab-peer: error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "shadowlab-peer: error: " << e.what() << "\n";
  }
  return 2;
}
