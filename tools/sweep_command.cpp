// shadowlab sweep: the diff over a grid of technique parameter values, written
// as DIR/sweep.csv, DIR/sweep.json and DIR/index.html (a Chart.js line chart of
// every error class against the grid, the best point and its diff).
#include <algorithm>
#include <iostream>
#include <set>

#include <fmt/format.h>

#include "tools/commands.h"
#include "tools/diff_common.h"

namespace sl::cli {

namespace {

struct SweepFlags {
  JudgeFlags judge;
  std::vector<std::string> params;
  bool quiet = false;
};

// The ranges, each naming a parameter of the technique, once, and not also --set.
std::vector<report::ParameterRange> parseRanges(const SweepFlags& flags) {
  const Technique* technique = findTechnique(flags.judge.technique);
  if (!technique) throw UsageError("unknown technique '" + flags.judge.technique + "' (see 'shadowlab techniques')");
  std::vector<report::ParameterRange> ranges;
  std::set<std::string> seen;
  for (const std::string& text : flags.params) {
    report::ParameterRange range;
    try {
      range = report::parseParameterRange(text);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    bool declared = range.key == kTruthLightRadiusKey;
    for (const TechniqueParameter& p : technique->parameters()) declared |= p.name == range.key;
    if (!declared)
      throw UsageError("--param: technique '" + flags.judge.technique + "' has no parameter '" + range.key +
                       "' (see 'shadowlab techniques'; '" + kTruthLightRadiusKey + "' sweeps the truth's area lights)");
    const bool negative = std::any_of(range.values.begin(), range.values.end(), [](double v) { return v < 0.0; });
    if (range.key == kTruthLightRadiusKey && negative)
      throw UsageError("--param: light_radius must be >= 0");
    if (!seen.insert(range.key).second) throw UsageError("--param: '" + range.key + "' is swept twice");
    for (const std::string& set : flags.judge.sets)
      if (set.rfind(range.key + "=", 0) == 0) throw UsageError("--param: '" + range.key + "' is also given by --set");
    ranges.push_back(range);
  }
  return ranges;
}

std::string pointText(const std::vector<std::pair<std::string, double>>& values) {
  std::string text;
  for (const auto& [key, value] : values) text += (text.empty() ? "" : " ") + key + "=" + report::parameterText(value);
  return text;
}

// The technique parameters of one grid point: --set, then the swept values
// (the truth's light radius is not one of them).
std::vector<std::string> pointSets(const SweepFlags& flags, const std::vector<std::pair<std::string, double>>& point) {
  std::vector<std::string> sets = flags.judge.sets;
  for (const auto& [key, value] : point)
    if (key != kTruthLightRadiusKey) sets.push_back(key + "=" + report::parameterText(value));
  return sets;
}

float pointLightRadius(const SweepFlags& flags, const std::vector<std::pair<std::string, double>>& point) {
  for (const auto& [key, value] : point)
    if (key == kTruthLightRadiusKey) return float(value);
  return flags.judge.lightRadius;
}

int runSweep(const SweepFlags& flags) {
  // Step 1: every input, before anything is rendered.
  const std::vector<report::ParameterRange> ranges = parseRanges(flags);
  std::vector<std::vector<std::pair<std::string, double>>> grid;
  try {
    grid = report::sweepGrid(ranges);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::string chartJs = report::readChartJs();
  DiffSession session(flags.judge);

  // Step 2: the grid; the truth is computed once while the view stays.
  report::Sweep sweep;
  sweep.ranges = ranges;
  std::optional<report::DiffView> best;
  for (size_t i = 0; i < grid.size(); ++i) {
    session.setLightRadius(pointLightRadius(flags, grid[i]));
    report::DiffView view = session.run(pointSets(flags, grid[i]));
    if (!flags.quiet) {
      std::cerr << fmt::format("shadowlab: sweep {}/{} {}: {} false pixels ({:.3f} %){}\n", i + 1, grid.size(),
                               pointText(grid[i]), view.metrics.counts.falseTotal(), view.metrics.counts.falsePercent(),
                               session.truthReused() ? "" : ", truth computed");
    }
    sweep.points.push_back({grid[i], view.metrics});
    if (!best || view.metrics.counts.falseTotal() < best->metrics.counts.falseTotal()) best = std::move(view);
  }
  sweep.best = report::bestPoint(sweep.points);

  // Step 3: the files, the page last.
  const std::filesystem::path folder(flags.judge.report);
  makeOutputFolder(folder);
  writeTextFile(folder / "sweep.csv", report::sweepCsv(sweep));
  writeTextFile(folder / "sweep.json", report::sweepJson(sweep).dump(2) + "\n");
  writeTextFile(folder / "index.html", report::sweepPage(sweep, *best, chartJs));
  if (!flags.quiet) printSceneNotes(session.scene());
  std::cout << "report: " << (folder / "index.html").string() << " (least total error at "
            << pointText(sweep.points[sweep.best].values) << ")\n";
  return 0;
}

}  // namespace

Run addSweepCommand(CLI::App& app) {
  auto flags = std::make_shared<SweepFlags>();
  CLI::App* command = app.add_subcommand("sweep", "run the diff over a grid of technique parameters; chart the errors");
  addJudgeFlags(*command, flags->judge);
  command->add_option("--param", flags->params, "swept parameter KEY=FROM:TO:STEPS (STEPS >= 2 even steps) or KEY=V1,V2,... (repeatable)")
      ->required()
      ->allow_extra_args(false);
  command->add_flag("--quiet", flags->quiet, "no progress lines or scene notes on stderr");
  return [command, flags] { return command->parsed() ? runSweep(*flags) : -1; };
}

}  // namespace sl::cli
