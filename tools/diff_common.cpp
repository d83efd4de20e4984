#include "tools/diff_common.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <system_error>

#include "pipeline/blended_pass.h"
#include "pipeline/errors.h"
#include "pipeline/passes.h"
#include "pipeline/report/report_images.h"
#include "raster/conventions.h"
#include "techniques/reflections/mirrors.h"
#include "techniques/unshadowed.h"

namespace sl::cli {

namespace fs = std::filesystem;

void addJudgeFlags(CLI::App& command, JudgeFlags& flags) {
  command.add_option("--technique", flags.technique, "technique name (see 'shadowlab techniques')")->required();
  command.add_option("--set", flags.sets, "technique parameter KEY=VALUE (repeatable)")->allow_extra_args(false);
  command.add_option("--report", flags.report, "report folder (created if missing; its parent must exist)")->required();
  addJudgingFlags(command, flags);
}

void addJudgingFlags(CLI::App& command, JudgeFlags& flags) {
  addViewFlags(command, flags.view);
  command.add_option("--judge-light", flags.judgeLight, "index of the light whose shadows are judged")
      ->capture_default_str();
  command.add_option("--aliasing-radius", flags.aliasingRadius,
                     "a false pixel within this many pixels of a true shadow boundary is aliasing")
      ->capture_default_str();
  command.add_option("--contact-fraction", flags.contactFraction,
                     "false light whose true occluder is closer than this fraction of the scene's diagonal is "
                     "leaking / peter-panning at contact")
      ->capture_default_str();
  command.add_option("--light-radius", flags.lightRadius,
                     "the truth's area lights: sphere radius (world units) of point lights, cone angle (radians) of "
                     "directional ones; 0 = hard shadows")
      ->capture_default_str();
  command.add_option("--area-samples", flags.areaSamples, "stratified truth samples per pixel and area light")
      ->capture_default_str();
  command.add_option("--stencil-count", flags.stencilCounting,
                     "check the stencil against the count a correct technique holds: none, closed (silhouette "
                     "volumes), triangles (one volume per triangle), signed (front +1, back -1)")
      ->capture_default_str();
  command.add_option("--reflection-threshold", flags.reflectionThreshold,
                     "a mirror pixel whose reflection is off by more than this in some channel (linear) is wrong")
      ->capture_default_str();
}

// ---- Session ---------------------------------------------------------------------

DiffSession::DiffSession(const JudgeFlags& flags,
                         const std::vector<std::pair<const Technique*, std::vector<std::string>>>& alsoRun)
    : flags_(flags), context_({flags.view.threads, raster::kDefaultTileSize}) {
  // Step 1: every flag, before the scene is read.
  technique_ = findTechnique(flags.technique);
  if (!technique_) throw UsageError("unknown technique '" + flags.technique + "' (see 'shadowlab techniques')");
  technique_->parse(flags.sets);  // unknown keys fail here
  for (const auto& [technique, sets] : alsoRun) technique->parse(sets);
  checkOutputFolder(flags.report, "--report");
  if (flags.aliasingRadius < 0 || flags.aliasingRadius > 1000)
    throw UsageError("--aliasing-radius must be in [0, 1000] pixels");
  if (!(flags.contactFraction >= 0.0f && flags.contactFraction <= 1.0f))
    throw UsageError("--contact-fraction must be in [0, 1]");
  if (flags.stencilCounting != "none" && !report::expectedStencilByName(flags.stencilCounting))
    throw UsageError("--stencil-count '" + flags.stencilCounting + "' is not none, closed, triangles or signed");
  if (flags.view.threads < 0) throw UsageError("--threads must be >= 0");
  if (!(flags.lightRadius >= 0.0f) || !std::isfinite(flags.lightRadius)) throw UsageError("--light-radius must be >= 0");
  if (flags.areaSamples < 1 || flags.areaSamples > 4096) throw UsageError("--area-samples must be in [1, 4096]");
  if (!(flags.reflectionThreshold > 0.0 && flags.reflectionThreshold <= 1.0))
    throw UsageError("--reflection-threshold must be in (0, 1]");
  lightRadius_ = flags.lightRadius;

  // Step 2: the scene and the view.
  scene_ = loadScene(flags.view);
  technique_->prepareScene(scene_, technique_->parse(flags.sets));
  for (const auto& [technique, sets] : alsoRun) technique->prepareScene(scene_, technique->parse(sets));
  request_ = makeRequest(scene_, flags.view);
  request_.scene = &scene_;
  request_.recordShadowCasters = true;  // lets the report tell acne from other false shadow
  request_.recordStencilFill = true;    // the report's fill heat map
  if (request_.lights.empty()) throw UsageError("the scene has no light to judge");
  if (flags.judgeLight < 0 || size_t(flags.judgeLight) >= request_.lights.size())
    throw UsageError("--judge-light " + std::to_string(flags.judgeLight) + ": the scene has " +
                     std::to_string(request_.lights.size()) + " light(s)");
  classifyOptions_.light = flags.judgeLight;
  request_.stencilLight = flags.judgeLight;  // the stencil the truth's crossings check
  classifyOptions_.aliasingRadius = flags.aliasingRadius;
  classifyOptions_.contactDistance = report::contactDistanceFor(scene_, flags.contactFraction);
  classifyOptions_.expectedStencil = report::expectedStencilByName(flags.stencilCounting);
  groundTruth_ = std::make_unique<truth::GroundTruth>(scene_);
}

DiffSession::~DiffSession() = default;

report::DiffView DiffSession::run(const Technique& technique, const std::vector<std::string>& sets) {
  const ParameterSet parameters = technique.parse(sets);
  const std::vector<Light>& lights = request_.lights;

  // Step 1: the technique's frame.
  Frame frame;
  technique.render(context_, request_, parameters, frame);

  // Step 2: the truth, for the very surfaces the frame holds; kept while they stay.
  const bool reflections = !frame.reflection.empty();
  const std::vector<int32_t> mirrors = reflections ? frame.mirrorMeshes : std::vector<int32_t>{};
  const std::array<float, 2> mirrorTracing{float(frame.reflectionDepth), frame.mirrorOpacity};
  truthReused_ = truth_ && frame.position == truthPositions_ && frame.primitiveId == truthPrimitives_ &&
                 truthLightRadius_ == lightRadius_ && truthReflections_ == reflections && truthMirrors_ == mirrors &&
                 truthMirrorTracing_ == mirrorTracing;
  if (!truthReused_) {
    truth::TruthOptions options;
    options.threads = flags_.view.threads;
    options.crossings = true;
    options.crossingsLight = flags_.judgeLight;
    options.lightRadius = lightRadius_;
    options.areaSamples = flags_.areaSamples;
    truth::traceReflectionsOf(frame, options);  // the reflection techniques' mirrors, as deep as they go
    truthLightRadius_ = lightRadius_;
    truthReflections_ = reflections;
    truthMirrors_ = mirrors;
    truthMirrorTracing_ = mirrorTracing;
    truth_ = groundTruth_->compute(frame, request_.camera, lights, options);
    truthPositions_ = frame.position;
    truthPrimitives_ = frame.primitiveId;
  }

  // Step 3: classify and describe.
  report::DiffView view;
  view.classification = report::classify(frame, *truth_, lights, classifyOptions_);
  report::DiffMetrics& m = view.metrics;
  m.scene = flags_.view.scenePath.empty() ? "built-in default scene" : flags_.view.scenePath;
  m.width = frame.width;
  m.height = frame.height;
  m.camera = request_.camera;
  m.lightIndex = flags_.judgeLight;
  m.light = lights[size_t(flags_.judgeLight)];
  m.lightCount = int(lights.size());
  m.technique = std::string(technique.name());
  for (const TechniqueParameter& p : technique.parameters()) m.parameters.emplace_back(p.name, parameters.text(p.name));
  m.parameters.emplace_back(std::string("truth ") + kTruthLightRadiusKey, fmt::format("{}", lightRadius_));
  m.aliasingRadius = flags_.aliasingRadius;
  m.contactDistance = classifyOptions_.contactDistance;
  m.stencilCounting = flags_.stencilCounting == "none" ? "" : flags_.stencilCounting;
  m.truthRays = truth_->raysCast;
  report::setFigures(m, view.classification);
  m.stencilFill = report::stencilFillOf(frame.stencilFill);
  view.stencilFill = frame.stencilFill;
  m.reflection = report::reflectionErrorOf(frame, *truth_, flags_.reflectionThreshold);
  if (m.reflection) {
    view.reflection = report::reflectionImage(frame.reflection, frame.width, frame.height);
    view.truthReflection = report::reflectionImage(truth_->reflectionColor, frame.width, frame.height);
    view.reflectionError = report::reflectionErrorPerPixel(frame, *truth_);
  }

  // Step 4: the pictures. The truth image is the technique's own G-buffer
  // shaded with the truth's visibility, so the two differ in shadows alone.
  view.technique = srgbImage(frame.color, frame.width, frame.height);
  Frame truthFrame = frame;
  truthFrame.visibility = truth_->visibility;
  raster::Framebuffer& gbuffer = context_.framebuffers.get("gbuffer", gbufferDesc(frame.width, frame.height));
  const auto& gbufferPosition = gbuffer.color(kGBufferPosition);
  const bool sameSurfaces = std::equal(gbufferPosition.begin(), gbufferPosition.end(), frame.position.begin(),
                                       frame.position.end());
  if (sameSurfaces) {
    shadeLambert(context_.rasterizer, gbuffer, lights, truthFrame);
    const std::vector<DrawItem> items = makeDrawList(scene_);
    drawBlendedSurfaces(context_, items, cameraClipFromWorld(request_), request_.camera.eye, lights, gbuffer,
                        truthFrame);
  } else {
    // The technique drew its camera view elsewhere: grey Lambert on its surfaces.
    for (size_t p = 0; p < truthFrame.color.size(); ++p) {
      if (frame.position[p].w <= 0.0f) continue;
      const float irradiance =
          lambertIrradiance(lights, glm::vec3(frame.position[p]), glm::vec3(frame.normal[p]),
                            truthFrame.visibility.data() + p * lights.size(), ShadingOptions{}.ambient);
      truthFrame.color[p] = glm::vec4(glm::vec3(0.8f * irradiance), 1.0f);
    }
  }
  if (m.reflection) {
    // The truth's mirrors show the truth's reflections, drawn the same way.
    truthFrame.reflection = truth_->reflectionColor;
    composeMirrorPixels(context_.rasterizer, frame.mirrorOpacity, truthFrame);
  }
  view.truth = srgbImage(truthFrame.color, frame.width, frame.height);
  return view;
}

// ---- Writing ---------------------------------------------------------------------

void writeDiffReport(const fs::path& folder, const report::DiffView& view) {
  makeOutputFolder(folder);
  writePng(folder / "technique.png", view.technique);
  writePng(folder / "truth.png", view.truth);
  writePng(folder / "errors.png", report::errorMap(view.classification, view.technique));
  if (!view.stencilFill.empty()) writePng(folder / "fill.png", report::fillHeatMap(view.stencilFill, view.technique));
  if (view.metrics.reflection) {
    writePng(folder / "reflection.png", view.reflection);
    writePng(folder / "truth_reflection.png", view.truthReflection);
    writePng(folder / "reflection_errors.png",
             report::reflectionErrorMap(view.reflectionError, view.metrics.reflection->threshold, view.technique));
  }
  writeTextFile(folder / "metrics.json", toJson(view.metrics).dump(2) + "\n");
  // The page last: once it is there, everything it describes is too.
  writeTextFile(folder / "index.html", report::diffPage(view));
}

}  // namespace sl::cli
