#pragma once
/// The `penumbra` subcommands. Each registers its options on the CLI11 app and returns the function that
/// runs it; main() parses, runs the chosen one, and turns InputError into exit code 2.
#include <CLI/CLI.hpp>
#include <functional>

namespace penumbra::cli {

using Run = std::function<int()>;

/// A subcommand: its CLI11 node and what runs it once parsed.
struct Command {
  CLI::App* app;
  Run run;
};

Command addInfoCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addSolveCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addProbeCommand(CLI::App& app);
Command addStudyCommand(CLI::App& app);
Command addDmCommand(CLI::App& app);
Command addReferenceCommand(CLI::App& app);

}  // namespace penumbra::cli
