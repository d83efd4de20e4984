#include "pipeline/report/sweep.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace sl::report {

namespace {

double parseNumber(const std::string& text, const std::string& whole) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw std::invalid_argument("--param '" + whole + "': '" + text + "' is not a finite number");
  return value;
}

}  // namespace

ParameterRange parseParameterRange(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string form = "is not KEY=FROM:TO:STEPS or KEY=V1,V2,...";
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param '" + text + "' " + form);
  ParameterRange r;
  r.key = text.substr(0, eq);
  const std::string range = text.substr(eq + 1);
  if (range.find(',') != std::string::npos) {
    // The list form: every value as given.
    for (size_t begin = 0;;) {
      const size_t comma = range.find(',', begin);
      const double value = parseNumber(range.substr(begin, comma - begin), text);
      for (const double earlier : r.values)
        if (earlier == value) throw std::invalid_argument("--param '" + text + "': " + parameterText(value) + " is listed twice");
      r.values.push_back(value);
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
    if (r.values.size() > 10000) throw std::invalid_argument("--param '" + text + "': more than 10000 values");
    return r;
  }
  const size_t first = range.find(':');
  const size_t second = first == std::string::npos ? first : range.find(':', first + 1);
  if (second == std::string::npos || range.find(':', second + 1) != std::string::npos)
    throw std::invalid_argument("--param '" + text + "' " + form);
  const double from = parseNumber(range.substr(0, first), text);
  const double to = parseNumber(range.substr(first + 1, second - first - 1), text);
  const std::string steps = range.substr(second + 1);
  int count = 0;
  const auto [end, error] = std::from_chars(steps.data(), steps.data() + steps.size(), count);
  if (steps.empty() || error != std::errc() || end != steps.data() + steps.size() || count < 2 || count > 10000)
    throw std::invalid_argument("--param '" + text + "': STEPS must be an integer in [2, 10000]");
  if (from == to) throw std::invalid_argument("--param '" + text + "': FROM equals TO");
  // Each step rounded to 12 significant digits, so that 0:0.1:11 gives 0.03
  // (what a person types and reads), not 0.030000000000000006.
  for (int i = 0; i < count; ++i) {
    const double exact = from + (to - from) * double(i) / double(count - 1);
    r.values.push_back(std::stod(fmt::format("{:.12g}", exact)));
  }
  return r;
}

std::string parameterText(double value) {
  if (value == 0.0) return "0";  // not "-0"
  return fmt::format("{}", value);
}

std::vector<std::vector<std::pair<std::string, double>>> sweepGrid(const std::vector<ParameterRange>& ranges,
                                                                   size_t maxPoints) {
  size_t total = 1;
  for (const ParameterRange& r : ranges) {
    total *= size_t(r.steps());
    if (total > maxPoints) throw std::invalid_argument(fmt::format("the sweep has more than {} points", maxPoints));
  }
  std::vector<std::vector<std::pair<std::string, double>>> grid;
  if (ranges.empty()) return grid;
  for (size_t index = 0; index < total; ++index) {
    // Mixed-radix digits of the index, the last range fastest.
    std::vector<std::pair<std::string, double>> point(ranges.size());
    size_t rest = index;
    for (size_t k = ranges.size(); k-- > 0;) {
      const int i = int(rest % size_t(ranges[k].steps()));
      rest /= size_t(ranges[k].steps());
      point[k] = {ranges[k].key, ranges[k].value(i)};
    }
    grid.push_back(std::move(point));
  }
  return grid;
}

size_t bestPoint(const std::vector<SweepPoint>& points) {
  size_t best = 0;
  for (size_t i = 1; i < points.size(); ++i)
    if (points[i].metrics.counts.falseTotal() < points[best].metrics.counts.falseTotal()) best = i;
  return best;
}

std::string sweepCsv(const Sweep& sweep) {
  std::string csv;
  for (const ParameterRange& r : sweep.ranges) csv += r.key + ",";
  csv +=
      "counted,excluded,correct_lit,correct_shadowed,false_shadow_acne,false_shadow_other,false_light_contact,"
      "false_light_other,false_aliasing,false_bias_or_algorithm,false_total,false_percent,visibility_mae,"
      "visibility_rms,stencil_count_errors\n";
  for (const SweepPoint& point : sweep.points) {
    for (const auto& value : point.values) csv += parameterText(value.second) + ",";
    const DiffMetrics& m = point.metrics;
    const ClassCounts& c = m.counts;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},{}\n", c.counted, c.excluded,
                       c.correctLit, c.correctShadowed, c.falseShadowAcne, c.falseShadowOther, c.falseLightContact,
                       c.falseLightOther, c.aliasing(), c.bias(), c.falseTotal(), c.falsePercent(), m.visibilityMae,
                       m.visibilityRms, m.stencilCountErrors);
  }
  return csv;
}

nlohmann::ordered_json sweepJson(const Sweep& sweep) {
  using Json = nlohmann::ordered_json;
  Json j;
  Json ranges = Json::array();
  for (const ParameterRange& r : sweep.ranges)
    ranges.push_back(Json{{"key", r.key},
                          {"from", r.values.front()},
                          {"to", r.values.back()},
                          {"steps", r.steps()},
                          {"values", r.values}});
  j["parameters"] = ranges;
  Json points = Json::array();
  for (const SweepPoint& point : sweep.points) {
    Json values = Json::object();
    for (const auto& [key, value] : point.values) values[key] = value;
    points.push_back(Json{{"values", values}, {"metrics", toJson(point.metrics)}});
  }
  j["points"] = points;
  if (!sweep.points.empty()) {
    const SweepPoint& best = sweep.points[sweep.best];
    Json values = Json::object();
    for (const auto& [key, value] : best.values) values[key] = value;
    j["best"] = Json{{"index", sweep.best}, {"values", values}, {"false_total", best.metrics.counts.falseTotal()}};
  }
  return j;
}

}  // namespace sl::report
