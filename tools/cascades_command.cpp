// shadowlab cascades: the measurements of cascaded-shadow-map
// (techniques/cascade_measure.h) on any scene and view: the split distances,
// each cascade's texels per screen pixel (beside one shadow-map of the same
// size), and, over a camera path, the frame-to-frame fraction of pixels and
// of fixed world points whose visibility changed, stable = 1 against
// stable = 0, with the truth's pixel changes as the motion's own share.
// Figures for the README, never assertions.
#include <algorithm>
#include <iostream>

#include <fmt/format.h>

#include "pipeline/truth/ground_truth.h"
#include "techniques/cascade_measure.h"
#include "tools/cli_common.h"
#include "tools/commands.h"

namespace sl::cli {

namespace {

struct CascadesFlags {
  ViewFlags view;
  std::vector<std::string> sets;
  int light = -1;  // -1: the first directional light
  int frames = 30;
  std::string translate;  // X,Y,Z world units per frame; empty: a thousandth of the diagonal, to the right
  float panDegrees = 0.0f;
};

int chosenLight(const FrameRequest& request, int light) {
  if (light >= 0) {
    if (light >= int(request.lights.size())) throw UsageError("--light-index: no such light");
    return light;
  }
  for (size_t l = 0; l < request.lights.size(); ++l)
    if (request.lights[l].type == Light::Type::Directional) return int(l);
  throw UsageError("the scene has no directional light (see --light)");
}

double largest(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

void printSampling(RenderContext& context, const FrameRequest& request, const ParameterSet& parameters, int light) {
  const Technique& technique = *findTechnique("cascaded-shadow-map");
  const Frame frame = technique.render(context, request, parameters);
  CascadedShadow shadow;
  const CascadeSettings settings = cascadeSettings(parameters);
  shadow.build(context, makeDrawList(*request.scene), request, request.lights[size_t(light)], settings, false);
  const CascadeCamera camera = cascadeCamera(request);
  std::cout << "splits (view depth, world units):";
  for (const float split : shadow.splits()) std::cout << fmt::format(" {:.4g}", split);
  std::cout << "\n";
  const std::vector<CascadeSampling> sampling = texelsPerPixel(frame, camera, shadow);
  for (size_t c = 0; c < sampling.size(); ++c) {
    std::cout << fmt::format("cascade {}: {} pixels, texel {:.4g} world units, median {:.3g} texels per pixel\n", c,
                             sampling[c].pixels, sampling[c].texelWorldSize, sampling[c].medianTexelsPerPixel);
  }
  const float single = fitLightView(*request.scene, request.lights[size_t(light)], settings.size).texelWorldSize;
  std::cout << fmt::format("one map of {} texels (shadow-map): texel {:.4g} world units, median {:.3g} texels per pixel\n",
                           settings.size, single, medianTexelsPerPixel(frame, camera, single));
}

int runCascades(const CascadesFlags& flags) {
  if (flags.frames < 2 || flags.frames > 1000) throw UsageError("--frames must be in [2, 1000]");
  const Scene scene = loadScene(flags.view);
  const FrameRequest request = makeRequest(scene, flags.view);
  const int light = chosenLight(request, flags.light);
  const Technique& technique = *findTechnique("cascaded-shadow-map");
  RenderContext context({flags.view.threads, raster::kDefaultTileSize});
  printSampling(context, request, technique.parse(flags.sets), light);

  // The camera path.
  glm::vec3 translate;
  if (flags.translate.empty()) {
    const glm::vec3 forward = glm::normalize(request.camera.target - request.camera.eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, request.camera.up));
    translate = right * (glm::length(scene.boundsMax - scene.boundsMin) / 1000.0f);
  } else {
    translate = parseVec3(flags.translate, "--translate");
  }
  const std::vector<Camera> path = cameraPath(request.camera, flags.frames, translate, glm::radians(flags.panDegrees));
  std::cout << fmt::format("motion: {} frames, translate {:.4g},{:.4g},{:.4g} world units and pan {:.4g} degrees per frame\n",
                           flags.frames, translate.x, translate.y, translate.z, flags.panDegrees);

  // Stable against tight; the truth's changes from the first run's frames.
  const truth::GroundTruth groundTruth(scene);
  truth::TruthOptions truthOptions;
  truthOptions.crossings = false;
  truthOptions.threads = flags.view.threads;
  std::vector<double> truthChanged;
  Frame previousFrame;
  std::vector<float> previousTruth;
  const MotionFrameHook judgeTruth = [&](const FrameRequest& moved, const Frame& frame) {
    const truth::TruthFrame truth = groundTruth.compute(frame, moved.camera, moved.lights, truthOptions);
    if (!previousTruth.empty()) {
      truthChanged.push_back(changedFraction(previousTruth, truth.visibility, coveredInBoth(previousFrame, frame),
                                             frame.lightCount, light));
    }
    previousFrame = frame;
    previousTruth = truth.visibility;
  };
  for (const char* stable : {"stable=1", "stable=0"}) {
    std::vector<std::string> sets = flags.sets;
    sets.push_back(stable);
    const MotionFigures figures = measureCameraMotion(context, request, technique.parse(sets), light, path,
                                                      truthChanged.empty() ? judgeTruth : MotionFrameHook());
    std::cout << fmt::format(
        "  {}: pixels changed per frame mean {:.4f}% max {:.4f}%; world points changed mean {:.4f}% max {:.4f}%\n",
        stable, 100.0 * figures.meanPixelsChanged(), 100.0 * largest(figures.pixelsChanged),
        100.0 * figures.meanWorldPointsChanged(), 100.0 * largest(figures.worldPointsChanged));
  }
  double truthMean = 0.0;
  for (const double f : truthChanged) truthMean += f / double(truthChanged.size());
  std::cout << fmt::format("  truth: pixels changed per frame mean {:.4f}% max {:.4f}% (the motion's own share)\n",
                           100.0 * truthMean, 100.0 * largest(truthChanged));
  printSceneNotes(scene);
  return 0;
}

}  // namespace

Run addCascadesCommand(CLI::App& app) {
  auto flags = std::make_shared<CascadesFlags>();
  CLI::App* command = app.add_subcommand(
      "cascades", "measure cascaded-shadow-map: texels per pixel per cascade, shadow changes under camera motion");
  addViewFlags(*command, flags->view);
  command->add_option("--set", flags->sets, "cascaded-shadow-map parameter KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  command->add_option("--light-index", flags->light, "the light measured; default the first directional one");
  command->add_option("--frames", flags->frames, "frames of the camera path")->capture_default_str();
  command->add_option("--translate", flags->translate,
                      "X,Y,Z world units per frame; default a thousandth of the bounds' diagonal to the right");
  command->add_option("--pan", flags->panDegrees, "degrees per frame about the camera's up vector")
      ->capture_default_str();
  return [command, flags] { return command->parsed() ? runCascades(*flags) : -1; };
}

}  // namespace sl::cli
