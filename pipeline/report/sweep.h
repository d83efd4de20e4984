// A parameter sweep: the grid of technique parameter values, the metrics of
// each point, the best point, and their CSV and JSON forms.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/report/metrics.h"

namespace sl::report {

// The values one parameter takes, in order: KEY=FROM:TO:STEPS gives STEPS
// values evenly spaced from FROM to TO, both included; KEY=V1,V2,... gives
// those values (map sizes 512,1024,...,8192, which even steps cannot give).
struct ParameterRange {
  std::string key;
  std::vector<double> values;  // >= 2, all different
  int steps() const { return int(values.size()); }
  double value(int i) const { return values[size_t(i)]; }
};
// Parses "KEY=FROM:TO:STEPS" or "KEY=V1,V2,..."; throws std::invalid_argument
// naming the problem (missing parts, non-numbers, fewer than 2 or more than
// 10000 values, FROM == TO, a value listed twice).
ParameterRange parseParameterRange(const std::string& text);
// A value as the text given to --set (shortest round-trip form: 1024, 0.25).
std::string parameterText(double value);

struct SweepPoint {
  std::vector<std::pair<std::string, double>> values;  // one per range, in range order
  DiffMetrics metrics;
};

struct Sweep {
  std::vector<ParameterRange> ranges;
  std::vector<SweepPoint> points;  // the grid, first range varying slowest
  size_t best = 0;                 // least counts.falseTotal(), the first of equals
};

// Every combination, first range slowest; throws std::invalid_argument above
// maxPoints.
std::vector<std::vector<std::pair<std::string, double>>> sweepGrid(const std::vector<ParameterRange>& ranges,
                                                                   size_t maxPoints = 10000);
// Index of the point with the least total error.
size_t bestPoint(const std::vector<SweepPoint>& points);

// One header row, then one row per point: the parameters, then every figure.
std::string sweepCsv(const Sweep& sweep);
// The ranges, every point's metrics (as metrics.json) and the best point.
nlohmann::ordered_json sweepJson(const Sweep& sweep);

}  // namespace sl::report
