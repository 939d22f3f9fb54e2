// penumbra: the command-line program. Thin: parse, run the subcommand, report. The one top-level catch.
#include <tbb/global_control.h>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"penumbra: hierarchical radiosity with exact visibility and discontinuity meshes"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  const std::vector<penumbra::cli::Command> commands = {
      penumbra::cli::addInfoCommand(app),
      penumbra::cli::addRenderCommand(app),
      penumbra::cli::addSolveCommand(app),
      penumbra::cli::addCompareCommand(app),
      penumbra::cli::addProbeCommand(app),
      penumbra::cli::addStudyCommand(app),
      penumbra::cli::addDmCommand(app),
      penumbra::cli::addReferenceCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  std::unique_ptr<tbb::global_control> threadLimit;
  if (threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  try {
    for (const penumbra::cli::Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const penumbra::InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", e.line() > 0 ? (e.file() + ":" + std::to_string(e.line())).c_str()
                                                           : e.file().c_str(),
                 e.message().c_str());
    return 2;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
