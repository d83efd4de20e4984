// Every figure of one diff, with what was diffed (scene, view, judged light,
// technique and its parameters), and its JSON form (DIR/metrics.json).
//
// The JSON keeps the member order below (nlohmann::ordered_json) and holds no
// time stamps or timings, so the same run gives the same bytes. Infinite
// values (a far plane or a light range at infinity) are written as the
// string "inf".
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/report/classify.h"
#include "pipeline/report/reflection_error.h"
#include "pipeline/scene.h"

namespace sl::report {

// The stencil passes' fill (Frame::stencilFill): fragments covered per pixel,
// every light summed. The lecture's overdraw problem, as figures.
struct StencilFill {
  int64_t fragments = 0;      // over the whole frame
  double perPixel = 0.0;      // the mean over every pixel of the frame
  uint32_t maxPerPixel = 0;
  bool operator==(const StencilFill&) const = default;
};
// The figures of a per-pixel fill; nullopt for an empty one (no stencil passes).
std::optional<StencilFill> stencilFillOf(const std::vector<uint32_t>& fill);

struct DiffMetrics {
  // What was diffed.
  std::string scene;  // the glTF path, or "built-in default scene"
  int width = 0, height = 0;
  Camera camera;
  int lightIndex = 0;  // the judged light
  Light light;
  int lightCount = 0;
  std::string technique;
  std::vector<std::pair<std::string, std::string>> parameters;  // every declared parameter, as used

  // How it was judged (classify.h).
  int aliasingRadius = 2;        // pixels
  double contactDistance = 0.0;  // world units
  std::string stencilCounting;   // "closed", "triangles", "signed", or "" for no stencil check

  // The figures.
  ClassCounts counts;
  double visibilityMae = 0.0, visibilityRms = 0.0;
  bool stencilChecked = false;
  std::map<int, int64_t> stencilErrorHistogram;
  int64_t stencilCountErrors = 0;
  int64_t stencilCountErrorsAtEdges = 0;  // of stencilCountErrors, at a count edge (classify.h)
  int64_t stencilWrappedToZero = 0;  // true count a nonzero multiple of 256 (classify.h)
  std::optional<StencilFill> stencilFill;  // techniques with stencil passes
  std::optional<ReflectionError> reflection;  // reflection techniques (reflection_error.h)
  uint64_t truthRays = 0;

  // The verdict (exit status 1 when not passed).
  double failPercent = 100.0;                // pass while counts.falsePercent() <= this
  std::optional<int64_t> failCountErrors;    // pass while stencilCountErrors <= this (when given)
  bool passed() const;
};

// The classification's figures into `metrics` (the description fields are
// left as they are).
void setFigures(DiffMetrics& metrics, const Classification& classification);

nlohmann::ordered_json toJson(const DiffMetrics& metrics);
// Throws nlohmann::json::exception when a field is missing or of the wrong type.
DiffMetrics metricsFromJson(const nlohmann::ordered_json& json);

// The rows of the report's metrics table: (label, value as text).
std::vector<std::pair<std::string, std::string>> metricsTable(const DiffMetrics& metrics);

// The figures `shadowlab compare` sets side by side, in its table's order.
struct ComparisonFigure {
  const char* label;  // the table's column
  const char* key;    // the JSON name
  double value;
  int decimals;  // 0 for pixel counts
};
std::vector<ComparisonFigure> comparisonFigures(const DiffMetrics& metrics);

// "point" / "spot" / "directional".
const char* lightTypeName(Light::Type type);

}  // namespace sl::report
