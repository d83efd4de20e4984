// What `shadowlab diff` and `shadowlab sweep` share: their flags, the checks
// run before anything is rendered, and one diff (render the technique,
// compute or reuse the truth, classify, describe).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pipeline/render_context.h"
#include "pipeline/report/html_report.h"
#include "pipeline/report/reflection_error.h"
#include "pipeline/truth/ground_truth.h"
#include "tools/cli_common.h"

namespace sl::cli {

struct JudgeFlags {
  ViewFlags view;
  std::string technique;
  std::vector<std::string> sets;
  std::string report;           // the report folder
  int judgeLight = 0;           // index of the light the classification is for
  int aliasingRadius = 2;       // pixels
  float contactFraction = 0.02f;  // of the scene's bounds diagonal
  std::string stencilCounting = "none";  // none, closed, triangles, signed
  // The truth's area lights (TruthOptions::lightRadius): 0 judges against
  // hard shadows; larger values judge a technique against soft ones.
  float lightRadius = 0.0f;
  int areaSamples = 16;
  double reflectionThreshold = report::kDefaultReflectionThreshold;
};

// The one sweep key that is not a technique parameter: the truth's area-light
// radius, which every technique can be judged against.
inline constexpr const char* kTruthLightRadiusKey = "light_radius";

// --technique, --set, --report, and the judging flags below.
void addJudgeFlags(CLI::App& command, JudgeFlags& flags);
// How a frame is judged: --judge-light, --aliasing-radius, --contact-fraction,
// --light-radius, --area-samples, --stencil-count, and the view flags
// (`shadowlab compare` names its techniques its own way).
void addJudgingFlags(CLI::App& command, JudgeFlags& flags);

// One scene and view, judged for any number of parameter sets. The truth is
// computed once and kept while the frames' visible surfaces stay the same.
class DiffSession {
 public:
  // Loads the scene and checks every flag; throws UsageError or InputError.
  // `alsoRun`: further techniques, each with its --set assignments, that
  // run(technique, sets) will render (`shadowlab compare`); they are checked
  // and prepare the scene too, so that the truth sees what each one draws.
  explicit DiffSession(const JudgeFlags& flags,
                       const std::vector<std::pair<const Technique*, std::vector<std::string>>>& alsoRun = {});
  ~DiffSession();

  const Technique& technique() const { return *technique_; }
  // Renders with these --set assignments and judges the frame.
  report::DiffView run(const std::vector<std::string>& sets) { return run(*technique_, sets); }
  // The same for another technique given at construction.
  report::DiffView run(const Technique& technique, const std::vector<std::string>& sets);
  const Scene& scene() const { return scene_; }
  // The truth's area-light radius for the next run() (a new radius means a
  // new truth).
  void setLightRadius(float radius) { lightRadius_ = radius; }
  bool truthReused() const { return truthReused_; }

 private:
  JudgeFlags flags_;
  const Technique* technique_ = nullptr;
  Scene scene_;
  FrameRequest request_;
  RenderContext context_;
  report::ClassifyOptions classifyOptions_;
  std::unique_ptr<truth::GroundTruth> groundTruth_;
  // The last truth, and the surfaces it was computed for.
  std::optional<truth::TruthFrame> truth_;
  std::vector<glm::vec4> truthPositions_;
  std::vector<int32_t> truthPrimitives_;
  float lightRadius_ = 0.0f, truthLightRadius_ = 0.0f;
  bool truthReflections_ = false;
  std::vector<int32_t> truthMirrors_;
  std::array<float, 2> truthMirrorTracing_{};  // bounces, opacity
  bool truthReused_ = false;
};

// Writes DIR/technique.png, truth.png, errors.png, metrics.json and index.html.
void writeDiffReport(const std::filesystem::path& folder, const report::DiffView& view);

}  // namespace sl::cli
