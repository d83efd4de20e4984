// shadowlab compare: several techniques judged against one ground truth, for
// the same scene, view and light, written as DIR/compare.json, each
// technique's image and error map as DIR/TECHNIQUE.png and
// DIR/TECHNIQUE-errors.png, DIR/truth.png, and the self-contained
// DIR/index.html (a table of every technique's figures, then the pictures).
// Exit status 0, or 2 on bad input (nothing is written then).
#include <iostream>
#include <set>

#include <fmt/format.h>

#include "pipeline/report/report_images.h"
#include "tools/commands.h"
#include "tools/diff_common.h"

namespace sl::cli {

namespace {

namespace fs = std::filesystem;

struct CompareFlags {
  JudgeFlags judge;  // its technique and sets are left empty: the choices below hold them
  std::vector<std::string> techniques;
  std::vector<std::string> sets;  // TECH:KEY=VALUE
};

struct Choice {
  const Technique* technique = nullptr;
  std::vector<std::string> sets;  // KEY=VALUE
};

// Without --technique: every shadow map, PCF, and the ray-traced shadows.
std::vector<std::string> defaultTechniques() {
  std::vector<std::string> names;
  const auto wanted = [](std::string_view name) {
    return name == "pcf" || name == "raytraced-shadow" ||
           (name.size() >= 10 && name.substr(name.size() - 10) == "shadow-map");
  };
  for (const auto& technique : techniqueRegistry())
    if (wanted(technique->name())) names.emplace_back(technique->name());
  return names;
}

// The techniques, each once, with their TECH:KEY=VALUE assignments.
std::vector<Choice> parseChoices(const CompareFlags& flags) {
  const std::vector<std::string> names = flags.techniques.empty() ? defaultTechniques() : flags.techniques;
  std::vector<Choice> choices;
  std::set<std::string> seen;
  for (const std::string& name : names) {
    const Technique* technique = findTechnique(name);
    if (!technique) throw UsageError("unknown technique '" + name + "' (see 'shadowlab techniques')");
    if (!seen.insert(name).second) throw UsageError("--technique '" + name + "' is given twice");
    choices.push_back({technique, {}});
  }
  for (const std::string& set : flags.sets) {
    const size_t equals = set.find('=');
    const size_t colon = set.find(':');
    if (colon == std::string::npos || equals == std::string::npos || colon > equals || colon == 0)
      throw UsageError("--set '" + set + "': expected TECHNIQUE:KEY=VALUE");
    const std::string name = set.substr(0, colon);
    auto choice = std::find_if(choices.begin(), choices.end(),
                               [&](const Choice& c) { return c.technique->name() == name; });
    if (choice == choices.end()) throw UsageError("--set '" + set + "': '" + name + "' is not a compared technique");
    choice->sets.push_back(set.substr(colon + 1));
  }
  return choices;
}

std::string fileStem(const report::DiffView& view) { return view.metrics.technique; }

nlohmann::ordered_json compareJson(const std::vector<report::DiffView>& views, const std::vector<bool>& truthComputed) {
  using Json = nlohmann::ordered_json;
  const report::DiffMetrics& first = views.at(0).metrics;
  Json techniques = Json::array();
  for (size_t i = 0; i < views.size(); ++i) {
    const report::DiffMetrics& m = views[i].metrics;
    Json figures = Json::object();
    for (const report::ComparisonFigure& f : report::comparisonFigures(m))
      figures[f.key] = f.decimals == 0 ? Json(int64_t(f.value)) : Json(f.value);
    techniques.push_back(Json{{"technique", m.technique},
                              {"image", fileStem(views[i]) + ".png"},
                              {"errors", fileStem(views[i]) + "-errors.png"},
                              {"truth_computed", bool(truthComputed[i])},
                              {"figures", figures},
                              {"metrics", report::toJson(m)}});
  }
  return Json{{"scene", first.scene},
              {"width", first.width},
              {"height", first.height},
              {"judged_light", first.lightIndex},
              {"techniques", techniques}};
}

int runCompare(CompareFlags flags) {
  // Step 1: every input, before anything is rendered.
  const std::vector<Choice> choices = parseChoices(flags);
  if (choices.empty()) throw UsageError("no technique to compare");
  flags.judge.technique = std::string(choices[0].technique->name());
  flags.judge.sets = choices[0].sets;
  std::vector<std::pair<const Technique*, std::vector<std::string>>> others;
  for (size_t i = 1; i < choices.size(); ++i) others.emplace_back(choices[i].technique, choices[i].sets);
  DiffSession session(flags.judge, others);

  // Step 2: every technique; the truth is computed again only for other surfaces.
  std::vector<report::DiffView> views;
  std::vector<bool> truthComputed;
  for (const Choice& choice : choices) {
    views.push_back(session.run(*choice.technique, choice.sets));
    truthComputed.push_back(!session.truthReused());
    const report::ClassCounts& c = views.back().metrics.counts;
    std::cerr << fmt::format("shadowlab: compare {}: {} false pixels ({:.3f} %){}\n", choice.technique->name(),
                             c.falseTotal(), c.falsePercent(), session.truthReused() ? "" : ", truth computed");
  }

  // Step 3: the files, the page last.
  const fs::path folder(flags.judge.report);
  makeOutputFolder(folder);
  writePng(folder / "truth.png", views[0].truth);
  for (const report::DiffView& view : views) {
    writePng(folder / (fileStem(view) + ".png"), view.technique);
    writePng(folder / (fileStem(view) + "-errors.png"), report::errorMap(view.classification, view.technique));
  }
  writeTextFile(folder / "compare.json", compareJson(views, truthComputed).dump(2) + "\n");
  writeTextFile(folder / "index.html", report::comparePage(views));
  printSceneNotes(session.scene());
  std::cout << "report: " << (folder / "index.html").string() << "\n";
  return 0;
}

}  // namespace

Run addCompareCommand(CLI::App& app) {
  auto flags = std::make_shared<CompareFlags>();
  CLI::App* command = app.add_subcommand(
      "compare", "judge several techniques against one ray-traced truth; write one HTML page comparing them");
  command->add_option("--technique", flags->techniques,
                      "a technique to compare (repeatable; default: every *shadow-map, pcf and raytraced-shadow)")
      ->allow_extra_args(false);
  command->add_option("--set", flags->sets, "a technique's parameter TECHNIQUE:KEY=VALUE (repeatable)")
      ->allow_extra_args(false);
  command->add_option("--report", flags->judge.report, "report folder (created if missing; its parent must exist)")
      ->required();
  addJudgingFlags(*command, flags->judge);
  return [command, flags] { return command->parsed() ? runCompare(*flags) : -1; };
}

}  // namespace sl::cli
