// The subcommands of `shadowlab`, each adding itself to the CLI11 app and
// returning the function that runs it after parsing.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace sl::cli {

using Run = std::function<int()>;

Run addRenderCommand(CLI::App& app);
Run addTechniquesCommand(CLI::App& app);
Run addBenchCommand(CLI::App& app);
Run addTruthCommand(CLI::App& app);
Run addDiffCommand(CLI::App& app);
Run addSweepCommand(CLI::App& app);
Run addCascadesCommand(CLI::App& app);
Run addCompareCommand(CLI::App& app);

}  // namespace sl::cli
