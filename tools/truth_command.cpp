// shadowlab truth: the Embree ground truth for one view, as images and a
// summary. The surface points are the unshadowed technique's G-buffer, the
// very points every technique shades (pipeline/passes.h).
//
// Outputs in DIR (created when missing, if its parent exists):
//   visibility.exr  one channel per light ("Y" for one, else "light0"...):
//                   1 lit, 0 shadowed, the fraction for area lights
//   crossings.exr   the --crossings-light: light-facing, away-facing, total crossings
//   primary.exr     1 where Embree and the rasterizer see different surfaces
//   summary.json    scene, camera, lights, options, pixel counts, rays: the
//                   same bytes for any thread count and run
//   timing.json     threads and seconds, which vary from run to run
#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "pipeline/errors.h"
#include "pipeline/image_io.h"
#include "pipeline/truth/ground_truth.h"
#include "tools/cli_common.h"
#include "tools/commands.h"

namespace sl::cli {

namespace {

namespace fs = std::filesystem;

struct TruthFlags {
  ViewFlags view;
  std::string out;
  float lightRadius = 0.0f;
  int areaSamples = 16;
  uint32_t seed = 1;
  int crossingsLight = 0;
};

// The output folder: an existing folder, or a missing one whose parent
// exists (made only once everything else has succeeded).
// The output folder, and no output file that would overwrite the input.
fs::path checkTruthFolder(const std::string& text, const std::vector<fs::path>& inputs) {
  const fs::path dir(text);
  checkOutputFolder(dir, "--out");
  std::error_code ec;
  for (const char* name : {"visibility.exr", "crossings.exr", "primary.exr", "summary.json", "timing.json"}) {
    for (const fs::path& input : inputs) {
      if (fs::weakly_canonical(dir / name, ec) == fs::weakly_canonical(input, ec)) {
        throw UsageError("--out '" + text + "': " + name + " would overwrite the input");
      }
    }
  }
  return dir;
}


nlohmann::ordered_json vec3Json(const glm::vec3& v) { return {v.x, v.y, v.z}; }

nlohmann::ordered_json lightJson(const Light& light) {
  const char* type = light.type == Light::Type::Point ? "point" : light.type == Light::Type::Spot ? "spot" : "directional";
  nlohmann::ordered_json json = {{"type", type}, {"name", light.name}};
  if (light.type != Light::Type::Directional) json["position"] = vec3Json(light.position);
  if (light.type != Light::Type::Point) json["direction"] = vec3Json(light.direction);
  if (std::isfinite(light.range)) json["range"] = light.range;
  if (light.type == Light::Type::Spot) {
    json["inner_cone_angle"] = light.innerConeAngle;
    json["outer_cone_angle"] = light.outerConeAngle;
  }
  return json;
}

nlohmann::ordered_json cameraJson(const Camera& camera) {
  nlohmann::ordered_json json = {{"source", camera.source}, {"eye", vec3Json(camera.eye)},
                                 {"target", vec3Json(camera.target)}, {"up", vec3Json(camera.up)},
                                 {"fov_y_degrees", camera.fovYDegrees}, {"near", camera.nearPlane}};
  if (std::isfinite(camera.farPlane)) {
    json["far"] = camera.farPlane;
  } else {
    json["far"] = "inf";
  }
  return json;
}

// Pixel counts: covered pixels whose surface Embree agrees on are the ones
// shadow statistics use; per light, how many of them are lit, shadowed or
// partly lit.
nlohmann::ordered_json countsJson(const Frame& frame, const truth::TruthFrame& truth) {
  const size_t pixels = truth.primaryMismatch.size();
  size_t covered = 0, mismatched = 0;
  std::vector<size_t> lit(size_t(truth.lightCount)), shadowed(size_t(truth.lightCount)),
      partial(size_t(truth.lightCount));
  for (size_t p = 0; p < pixels; ++p) {
    covered += frame.meshId[p] >= 0;
    if (truth.primaryMismatch[p]) {
      ++mismatched;
      continue;
    }
    if (frame.meshId[p] < 0) continue;
    for (size_t l = 0; l < size_t(truth.lightCount); ++l) {
      const float v = truth.visibility[p * size_t(truth.lightCount) + l];
      (v == 1.0f ? lit : v == 0.0f ? shadowed : partial)[l] += 1;
    }
  }
  nlohmann::ordered_json perLight = nlohmann::ordered_json::array();
  for (size_t l = 0; l < size_t(truth.lightCount); ++l) {
    perLight.push_back({{"lit", lit[l]}, {"shadowed", shadowed[l]}, {"partial", partial[l]}});
  }
  return {{"pixels", pixels},       {"covered", covered},  {"background", pixels - covered},
          {"mismatched", mismatched}, {"per_light", perLight}};
}

int runTruth(const TruthFlags& flags) {
  // Every flag is checked before anything is rendered or written.
  if (!(flags.lightRadius >= 0.0f) || !std::isfinite(flags.lightRadius)) {
    throw UsageError("--light-radius must be a finite number >= 0");
  }
  if (flags.areaSamples < 1 || flags.areaSamples > 65536) throw UsageError("--area-samples must be in [1, 65536]");
  if (flags.view.threads < 0) throw UsageError("--threads must be >= 0");
  const std::vector<fs::path> inputs = sceneInputs(flags.view);
  const fs::path dir = checkTruthFolder(flags.out, inputs);

  // The surface points: the unshadowed technique's G-buffer.
  const Scene scene = loadScene(flags.view);
  const FrameRequest request = makeRequest(scene, flags.view);
  if (request.lights.empty()) throw UsageError("the scene has no light (add one with --light)");
  if (flags.crossingsLight < 0 || size_t(flags.crossingsLight) >= request.lights.size())
    throw UsageError("--crossings-light " + std::to_string(flags.crossingsLight) + ": the scene has " +
                     std::to_string(request.lights.size()) + " light(s)");
  const Technique* unshadowed = findTechnique("unshadowed");
  RenderContext context({flags.view.threads, raster::kDefaultTileSize});
  const Frame frame = unshadowed->render(context, request, unshadowed->parse());

  // The truth, timed apart from the Embree build.
  truth::TruthOptions options;
  options.lightRadius = flags.lightRadius;
  options.areaSamples = flags.areaSamples;
  options.seed = flags.seed;
  options.crossingsLight = flags.crossingsLight;
  options.threads = flags.view.threads;
  const auto buildStart = std::chrono::steady_clock::now();
  const truth::GroundTruth groundTruth(scene);
  const auto traceStart = std::chrono::steady_clock::now();
  const truth::TruthFrame truth = groundTruth.compute(frame, request.camera, request.lights, options);
  const auto traceEnd = std::chrono::steady_clock::now();
  const double buildSeconds = std::chrono::duration<double>(traceStart - buildStart).count();
  const double traceSeconds = std::chrono::duration<double>(traceEnd - traceStart).count();

  // The images.
  const int width = truth.width, height = truth.height, lights = truth.lightCount;
  const size_t pixels = size_t(width) * size_t(height);
  const std::vector<std::string> lightNames = lightChannelNames(lights);
  ImageFloat visibility{width, height, lights, truth.visibility, lightNames};
  ImageFloat crossings{width, height, 3, std::vector<float>(pixels * 3), {"light_facing", "away_facing", "total"}};
  ImageFloat primary{width, height, 1, std::vector<float>(pixels), {"Y"}};
  for (size_t p = 0; p < pixels; ++p) {
    crossings.data[3 * p + 0] = float(truth.crossingsLightFacing[p]);
    crossings.data[3 * p + 1] = float(truth.crossingsAwayFacing[p]);
    crossings.data[3 * p + 2] = float(truth.crossingsLightFacing[p]) + float(truth.crossingsAwayFacing[p]);
    primary.data[p] = float(truth.primaryMismatch[p]);
  }

  // The summary.
  nlohmann::ordered_json lightList = nlohmann::ordered_json::array();
  for (const Light& light : request.lights) lightList.push_back(lightJson(light));
  nlohmann::ordered_json summary = {
      {"scene", flags.view.scenePath.empty() ? "default" : flags.view.scenePath},
      {"triangles", scene.triangleCount()},
      {"width", width},
      {"height", height},
      {"camera", cameraJson(request.camera)},
      {"lights", lightList},
      {"options",
       {{"light_radius", options.lightRadius},
        {"area_samples", options.areaSamples},
        {"seed", options.seed},
        {"crossings_light", options.crossingsLight}}},
      {"counts", countsJson(frame, truth)},
      {"rays", truth.raysCast},
  };
  const nlohmann::ordered_json timing = {
      {"threads", options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency())},
      {"build_seconds", buildSeconds},
      {"seconds", traceSeconds},
      {"rays_per_second", traceSeconds > 0.0 ? double(truth.raysCast) / traceSeconds : 0.0},
  };

  // Write: the folder last of all checks, then each file atomically.
  makeOutputFolder(dir);
  writeExr(dir / "visibility.exr", visibility);
  writeExr(dir / "crossings.exr", crossings);
  writeExr(dir / "primary.exr", primary);
  writeTextFile(dir / "summary.json", summary.dump(2) + "\n");
  writeTextFile(dir / "timing.json", timing.dump(2) + "\n");
  printSceneNotes(scene);
  return 0;
}

}  // namespace

Run addTruthCommand(CLI::App& app) {
  auto flags = std::make_shared<TruthFlags>();
  CLI::App* command = app.add_subcommand("truth", "Embree ground truth for a view: visibility, crossings, primary check");
  addViewFlags(*command, flags->view);
  command->add_option("--out", flags->out, "output folder (created if its parent exists)")->required();
  command->add_option("--light-radius", flags->lightRadius,
                      "area lights: sphere radius (world units) of point lights, cone angle (radians) of directional "
                      "ones; 0 = hard shadows")
      ->capture_default_str();
  command->add_option("--area-samples", flags->areaSamples, "stratified samples per pixel and area light")
      ->capture_default_str();
  command->add_option("--seed", flags->seed, "seed of every random choice")->capture_default_str();
  command->add_option("--crossings-light", flags->crossingsLight,
                      "the light (index) whose shadow-volume crossings crossings.exr counts")
      ->capture_default_str();
  return [command, flags] { return command->parsed() ? runTruth(*flags) : -1; };
}

}  // namespace sl::cli
