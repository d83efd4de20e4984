#include "pipeline/report/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

namespace sl::report {

using Json = nlohmann::ordered_json;

bool DiffMetrics::passed() const {
  if (counts.falsePercent() > failPercent) return false;
  if (failCountErrors && stencilCountErrors > *failCountErrors) return false;
  return true;
}

std::optional<StencilFill> stencilFillOf(const std::vector<uint32_t>& fill) {
  if (fill.empty()) return std::nullopt;
  StencilFill figures;
  for (const uint32_t n : fill) {
    figures.fragments += int64_t(n);
    figures.maxPerPixel = std::max(figures.maxPerPixel, n);
  }
  figures.perPixel = double(figures.fragments) / double(fill.size());
  return figures;
}

void setFigures(DiffMetrics& metrics, const Classification& classification) {
  metrics.counts = classification.counts;
  metrics.visibilityMae = classification.visibilityMae;
  metrics.visibilityRms = classification.visibilityRms;
  metrics.stencilChecked = classification.stencilChecked;
  metrics.stencilErrorHistogram = classification.stencilErrorHistogram;
  metrics.stencilCountErrors = classification.stencilCountErrors;
  metrics.stencilCountErrorsAtEdges = classification.stencilCountErrorsAtEdges;
  metrics.stencilWrappedToZero = classification.stencilWrappedToZero;
}

std::vector<ComparisonFigure> comparisonFigures(const DiffMetrics& metrics) {
  const ClassCounts& c = metrics.counts;
  return {
      {"false %", "false_percent", c.falsePercent(), 3},
      {"acne", "false_shadow_acne", double(c.falseShadowAcne), 0},
      {"other false shadow", "false_shadow_other", double(c.falseShadowOther), 0},
      {"contact false light (peter-panning)", "false_light_contact", double(c.falseLightContact), 0},
      {"other false light", "false_light_other", double(c.falseLightOther), 0},
      {"aliasing", "aliasing", double(c.aliasing()), 0},
      {"visibility MAE", "visibility_mae", metrics.visibilityMae, 5},
      {"stencil fill per pixel", "stencil_fill_per_pixel", metrics.stencilFill ? metrics.stencilFill->perPixel : 0.0,
       3},
      {"reflection RMS", "reflection_rms", metrics.reflection ? metrics.reflection->rms : 0.0, 5},
      {"mirror pixels over threshold %", "reflection_over_threshold_percent",
       metrics.reflection ? metrics.reflection->overPercent() : 0.0, 3},
  };
}

const char* lightTypeName(Light::Type type) {
  switch (type) {
    case Light::Type::Point: return "point";
    case Light::Type::Spot: return "spot";
    case Light::Type::Directional: return "directional";
  }
  return "?";
}

namespace {

// ---- Field helpers ----------------------------------------------------------------

Json number(double value) {
  if (std::isfinite(value)) return value;
  return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
}

double readNumber(const Json& value) {
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (text == "inf") return std::numeric_limits<double>::infinity();
    if (text == "-inf") return -std::numeric_limits<double>::infinity();
    if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  }
  return value.get<double>();
}

Json vec3(const glm::vec3& v) { return Json::array({v.x, v.y, v.z}); }
glm::vec3 readVec3(const Json& j) { return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()}; }

Light::Type readLightType(const std::string& name) {
  if (name == "spot") return Light::Type::Spot;
  if (name == "directional") return Light::Type::Directional;
  return Light::Type::Point;
}

// The stored counts and their JSON names, written and read by one table.
constexpr std::pair<const char*, int64_t ClassCounts::*> kCountFields[] = {
    {"background", &ClassCounts::background},
    {"excluded_primary_mismatch", &ClassCounts::excluded},
    {"excluded_facing_away", &ClassCounts::facingAway},
    {"counted", &ClassCounts::counted},
    {"correct_lit", &ClassCounts::correctLit},
    {"correct_shadowed", &ClassCounts::correctShadowed},
    {"false_shadow_acne", &ClassCounts::falseShadowAcne},
    {"false_shadow_other", &ClassCounts::falseShadowOther},
    {"false_light_contact", &ClassCounts::falseLightContact},
    {"false_light_other", &ClassCounts::falseLightOther},
    {"false_shadow_aliasing", &ClassCounts::falseShadowAliasing},
    {"false_light_aliasing", &ClassCounts::falseLightAliasing},
};

Json countsJson(const ClassCounts& c) {
  Json j;
  for (const auto& [name, field] : kCountFields) j[name] = c.*field;
  // Derived totals, written for readers; not read back.
  j["false_shadow"] = c.falseShadow();
  j["false_light"] = c.falseLight();
  j["false_total"] = c.falseTotal();
  j["false_aliasing"] = c.aliasing();
  j["false_bias_or_algorithm"] = c.bias();
  j["false_percent"] = c.falsePercent();
  return j;
}

ClassCounts readCounts(const Json& j) {
  ClassCounts c;
  for (const auto& [name, field] : kCountFields) c.*field = j.at(name).get<int64_t>();
  return c;
}

}  // namespace

// ---- JSON ------------------------------------------------------------------------

Json toJson(const DiffMetrics& m) {
  Json j;
  j["scene"] = m.scene;
  j["width"] = m.width;
  j["height"] = m.height;
  Json& camera = j["camera"];
  camera["eye"] = vec3(m.camera.eye);
  camera["target"] = vec3(m.camera.target);
  camera["up"] = vec3(m.camera.up);
  camera["fov_y_degrees"] = number(m.camera.fovYDegrees);
  camera["near"] = number(m.camera.nearPlane);
  camera["far"] = number(m.camera.farPlane);
  camera["source"] = m.camera.source;
  Json& light = j["light"];
  light["index"] = m.lightIndex;
  light["of"] = m.lightCount;
  light["type"] = lightTypeName(m.light.type);
  light["name"] = m.light.name;
  light["position"] = vec3(m.light.position);
  light["direction"] = vec3(m.light.direction);
  light["range"] = number(m.light.range);
  light["inner_cone"] = number(m.light.innerConeAngle);
  light["outer_cone"] = number(m.light.outerConeAngle);
  j["technique"] = m.technique;
  Json parameters = Json::object();
  for (const auto& [key, value] : m.parameters) parameters[key] = value;
  j["parameters"] = parameters;
  Json& judged = j["classification"];
  judged["aliasing_radius_pixels"] = m.aliasingRadius;
  judged["contact_distance"] = number(m.contactDistance);
  judged["lit_threshold"] = kLitThreshold;
  judged["stencil_counting"] = m.stencilCounting;
  j["counts"] = countsJson(m.counts);
  j["visibility_mae"] = m.visibilityMae;
  j["visibility_rms"] = m.visibilityRms;
  Json& stencil = j["stencil"];
  stencil["checked"] = m.stencilChecked;
  stencil["count_errors"] = m.stencilCountErrors;
  stencil["count_errors_at_edges"] = m.stencilCountErrorsAtEdges;
  stencil["wrapped_to_zero"] = m.stencilWrappedToZero;
  Json histogram = Json::object();
  for (const auto& [difference, pixels] : m.stencilErrorHistogram) histogram[std::to_string(difference)] = pixels;
  stencil["histogram"] = histogram;
  if (m.stencilFill) {
    stencil["fill"] = {{"fragments", m.stencilFill->fragments},
                       {"per_pixel", m.stencilFill->perPixel},
                       {"max_per_pixel", m.stencilFill->maxPerPixel}};
  } else {
    stencil["fill"] = nullptr;
  }
  if (m.reflection) {
    const ReflectionError& r = *m.reflection;
    j["reflection"] = {{"mirror_pixels", r.mirrorPixels}, {"rms", r.rms},
                       {"mae", r.mae},                    {"max", r.maxError},
                       {"threshold", r.threshold},        {"over_threshold", r.overThreshold},
                       {"over_threshold_percent", r.overPercent()}};
  } else {
    j["reflection"] = nullptr;
  }
  j["truth_rays"] = m.truthRays;
  Json& verdict = j["verdict"];
  verdict["fail_percent"] = number(m.failPercent);
  verdict["fail_count_errors"] = m.failCountErrors ? Json(*m.failCountErrors) : Json(nullptr);
  verdict["passed"] = m.passed();
  return j;
}

DiffMetrics metricsFromJson(const Json& j) {
  DiffMetrics m;
  m.scene = j.at("scene").get<std::string>();
  m.width = j.at("width").get<int>();
  m.height = j.at("height").get<int>();
  const Json& camera = j.at("camera");
  m.camera.eye = readVec3(camera.at("eye"));
  m.camera.target = readVec3(camera.at("target"));
  m.camera.up = readVec3(camera.at("up"));
  m.camera.fovYDegrees = float(readNumber(camera.at("fov_y_degrees")));
  m.camera.nearPlane = float(readNumber(camera.at("near")));
  m.camera.farPlane = float(readNumber(camera.at("far")));
  m.camera.source = camera.at("source").get<std::string>();
  const Json& light = j.at("light");
  m.lightIndex = light.at("index").get<int>();
  m.lightCount = light.at("of").get<int>();
  m.light.type = readLightType(light.at("type").get<std::string>());
  m.light.name = light.at("name").get<std::string>();
  m.light.position = readVec3(light.at("position"));
  m.light.direction = readVec3(light.at("direction"));
  m.light.range = float(readNumber(light.at("range")));
  m.light.innerConeAngle = float(readNumber(light.at("inner_cone")));
  m.light.outerConeAngle = float(readNumber(light.at("outer_cone")));
  m.technique = j.at("technique").get<std::string>();
  for (const auto& [key, value] : j.at("parameters").items()) m.parameters.emplace_back(key, value.get<std::string>());
  const Json& judged = j.at("classification");
  m.aliasingRadius = judged.at("aliasing_radius_pixels").get<int>();
  m.contactDistance = readNumber(judged.at("contact_distance"));
  m.stencilCounting = judged.at("stencil_counting").get<std::string>();
  m.counts = readCounts(j.at("counts"));
  m.visibilityMae = j.at("visibility_mae").get<double>();
  m.visibilityRms = j.at("visibility_rms").get<double>();
  const Json& stencil = j.at("stencil");
  m.stencilChecked = stencil.at("checked").get<bool>();
  m.stencilCountErrors = stencil.at("count_errors").get<int64_t>();
  m.stencilCountErrorsAtEdges = stencil.at("count_errors_at_edges").get<int64_t>();
  m.stencilWrappedToZero = stencil.at("wrapped_to_zero").get<int64_t>();
  for (const auto& [difference, pixels] : stencil.at("histogram").items())
    m.stencilErrorHistogram[std::stoi(difference)] = pixels.get<int64_t>();
  if (const Json& fill = stencil.at("fill"); !fill.is_null()) {
    m.stencilFill = StencilFill{fill.at("fragments").get<int64_t>(), fill.at("per_pixel").get<double>(),
                                fill.at("max_per_pixel").get<uint32_t>()};
  }
  if (const auto it = j.find("reflection"); it != j.end() && !it->is_null()) {
    const Json& r = *it;
    m.reflection = ReflectionError{r.at("mirror_pixels").get<int64_t>(), r.at("rms").get<double>(),
                                   r.at("mae").get<double>(),           r.at("max").get<double>(),
                                   r.at("threshold").get<double>(),     r.at("over_threshold").get<int64_t>()};
  }
  m.truthRays = j.at("truth_rays").get<uint64_t>();
  const Json& verdict = j.at("verdict");
  m.failPercent = readNumber(verdict.at("fail_percent"));
  if (!verdict.at("fail_count_errors").is_null()) m.failCountErrors = verdict.at("fail_count_errors").get<int64_t>();
  return m;
}

// ---- Table -----------------------------------------------------------------------

std::vector<std::pair<std::string, std::string>> metricsTable(const DiffMetrics& m) {
  const ClassCounts& c = m.counts;
  auto share = [&](int64_t n) {
    return c.counted ? fmt::format("{} ({:.3f} %)", n, 100.0 * double(n) / double(c.counted)) : std::to_string(n);
  };
  auto v3 = [](const glm::vec3& v) { return fmt::format("{:g}, {:g}, {:g}", v.x, v.y, v.z); };
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("scene", m.scene);
  rows.emplace_back("image", fmt::format("{} x {}", m.width, m.height));
  rows.emplace_back("camera", fmt::format("eye {}; target {}; fov {:g} deg ({})", v3(m.camera.eye),
                                          v3(m.camera.target), m.camera.fovYDegrees, m.camera.source));
  const bool directional = m.light.type == Light::Type::Directional;
  rows.emplace_back("judged light", fmt::format("{} of {}: {} {} {}", m.lightIndex, m.lightCount,
                                                lightTypeName(m.light.type), directional ? "travelling" : "at",
                                                v3(directional ? m.light.direction : m.light.position)));
  rows.emplace_back("technique", m.technique);
  std::string parameters;
  for (const auto& [key, value] : m.parameters) parameters += (parameters.empty() ? "" : ", ") + key + "=" + value;
  rows.emplace_back("parameters", parameters.empty() ? "(none)" : parameters);
  rows.emplace_back("pixels judged", std::to_string(c.counted));
  rows.emplace_back("excluded (primary ray disagrees)", std::to_string(c.excluded));
  rows.emplace_back("not judged (surface faces away from the light)", std::to_string(c.facingAway));
  rows.emplace_back("background", std::to_string(c.background));
  rows.emplace_back("correct lit", share(c.correctLit));
  rows.emplace_back("correct shadowed", share(c.correctShadowed));
  rows.emplace_back("false shadow: self-shadowing acne", share(c.falseShadowAcne));
  rows.emplace_back("false shadow: other", share(c.falseShadowOther));
  rows.emplace_back("false light: leaking / peter-panning at contact", share(c.falseLightContact));
  rows.emplace_back("false light: other", share(c.falseLightOther));
  rows.emplace_back("false, near a true boundary (aliasing)", share(c.aliasing()));
  rows.emplace_back("false, away from boundaries (bias / algorithm)", share(c.bias()));
  rows.emplace_back("false total", share(c.falseTotal()));
  rows.emplace_back("visibility MAE / RMS", fmt::format("{:.5f} / {:.5f}", m.visibilityMae, m.visibilityRms));
  if (m.stencilChecked) {
    std::string histogram;
    for (const auto& [difference, pixels] : m.stencilErrorHistogram)
      histogram += fmt::format("{}{:+d}: {}", histogram.empty() ? "" : ", ", difference, pixels);
    rows.emplace_back("stencil count errors (" + m.stencilCounting + ")", std::to_string(m.stencilCountErrors));
    rows.emplace_back("of them at a count edge (a face grazing the pixel) / elsewhere",
                      fmt::format("{} / {}", m.stencilCountErrorsAtEdges, m.stencilCountErrors - m.stencilCountErrorsAtEdges));
    rows.emplace_back("stencil - expected histogram", histogram);
    rows.emplace_back("true count a nonzero multiple of 256 (reads 0)", std::to_string(m.stencilWrappedToZero));
  }
  if (m.stencilFill) {
    rows.emplace_back("stencil fill: fragments (every light)", std::to_string(m.stencilFill->fragments));
    rows.emplace_back("stencil fill per pixel: mean / max",
                      fmt::format("{:.3f} / {}", m.stencilFill->perPixel, m.stencilFill->maxPerPixel));
  }
  if (m.reflection) {
    const ReflectionError& r = *m.reflection;
    rows.emplace_back("mirror pixels judged", std::to_string(r.mirrorPixels));
    rows.emplace_back("reflection color error: RMS / MAE / max (linear)",
                      fmt::format("{:.5f} / {:.5f} / {:.5f}", r.rms, r.mae, r.maxError));
    rows.emplace_back(fmt::format("mirror pixels off by more than {:g}", r.threshold),
                      fmt::format("{} ({:.3f} %)", r.overThreshold, r.overPercent()));
  }
  rows.emplace_back("aliasing radius / contact distance",
                    fmt::format("{} px / {:g} world units", m.aliasingRadius, m.contactDistance));
  rows.emplace_back("truth rays", std::to_string(m.truthRays));
  rows.emplace_back("verdict", fmt::format("{} (fail above {:g} % false{})", m.passed() ? "pass" : "FAIL",
                                           m.failPercent,
                                           m.failCountErrors ? fmt::format(" or {} count errors", *m.failCountErrors)
                                                             : std::string()));
  return rows;
}

}  // namespace sl::report
