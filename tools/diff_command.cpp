// shadowlab diff: one technique judged against the Embree ground truth, pixel
// by pixel, written as DIR/metrics.json and the self-contained DIR/index.html.
// Exit status as idiff gives it: 0 within the thresholds, 1 beyond, 2 bad input.
#include <iostream>

#include "tools/commands.h"
#include "tools/diff_common.h"

namespace sl::cli {

namespace {

struct DiffFlags {
  JudgeFlags judge;
  double failPercent = 100.0;
  std::optional<int64_t> failCountErrors;
};

int runDiff(const DiffFlags& flags) {
  if (!(flags.failPercent >= 0.0 && flags.failPercent <= 100.0)) throw UsageError("--fail-percent must be in [0, 100]");
  if (flags.failCountErrors && *flags.failCountErrors < 0) throw UsageError("--fail-count-errors must be >= 0");
  if (flags.failCountErrors && flags.judge.stencilCounting == "none")
    throw UsageError("--fail-count-errors needs --stencil-count (which count a correct stencil holds)");
  DiffSession session(flags.judge);
  report::DiffView view = session.run(flags.judge.sets);
  view.metrics.failPercent = flags.failPercent;
  view.metrics.failCountErrors = flags.failCountErrors;
  writeDiffReport(flags.judge.report, view);
  printSceneNotes(session.scene());
  std::cout << "report: " << (std::filesystem::path(flags.judge.report) / "index.html").string() << "\n";
  return view.metrics.passed() ? 0 : 1;
}

}  // namespace

Run addDiffCommand(CLI::App& app) {
  auto flags = std::make_shared<DiffFlags>();
  CLI::App* command =
      app.add_subcommand("diff", "judge a technique against the ray-traced truth; write an HTML report");
  addJudgeFlags(*command, flags->judge);
  command->add_option("--fail-percent", flags->failPercent, "exit 1 when more than this percentage of pixels is false")
      ->capture_default_str();
  command->add_option("--fail-count-errors", flags->failCountErrors,
                      "exit 1 when more pixels than this have a wrong stencil count (with --stencil-count)");
  return [command, flags] { return command->parsed() ? runDiff(*flags) : -1; };
}

}  // namespace sl::cli
