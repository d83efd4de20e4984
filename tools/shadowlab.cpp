// shadowlab: the command line. Every error is caught here and becomes one
// line on stderr and exit status 2 (as idiff uses it: 0 success, 1 a
// measured failure, 2 bad input or usage).
#include <iostream>

#include <CLI/CLI.hpp>

#include "tools/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"shadowlab: a software rasterizer for classic shadow and reflection techniques"};
  app.set_version_flag("--version", std::string("shadowlab ") + SHADOWLAB_VERSION);
  app.require_subcommand(1);
  const std::vector<sl::cli::Run> commands = {sl::cli::addRenderCommand(app), sl::cli::addTechniquesCommand(app),
                                              sl::cli::addBenchCommand(app), sl::cli::addTruthCommand(app),
                                              sl::cli::addDiffCommand(app), sl::cli::addSweepCommand(app),
                                              sl::cli::addCascadesCommand(app), sl::cli::addCompareCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "shadowlab: " << e.what() << " (see 'shadowlab --help')\n";
    return 2;
  }
  try {
    for (const auto& run : commands) {
      const int status = run();
      if (status >= 0) return status;
    }
  } catch (const std::bad_alloc&) {
    std::cerr << "shadowlab: error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "shadowlab: error: " << e.what() << "\n";
    return 2;
  }
  return 2;
}
