#pragma once
/// The `penumbra` subcommands. Each registers its options on the CLI11 app and returns the function that
/// runs it; main() parses, runs the chosen one, and turns InputError into exit code 2. `load` holds the
/// global loader options (--strict); it outlives the commands.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "scene/scene.h"

namespace penumbra::cli {

using Run = std::function<int()>;

/// A positive finite number (CLI::PositiveNumber refuses `inf` with a message that prints the largest
/// double in full).
inline CLI::Validator positiveNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "'" + s + "' is not a number";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        if (!(v > 0)) return "'" + s + "' is not positive";
        return {};
      },
      "POSITIVE");
}

/// A subcommand: its CLI11 node and what runs it once parsed.
struct Command {
  CLI::App* app;
  Run run;
};

Command addInfoCommand(CLI::App& app, const LoadOptions& load);
Command addRenderCommand(CLI::App& app, const LoadOptions& load);
Command addSolveCommand(CLI::App& app, const LoadOptions& load);
Command addCompareCommand(CLI::App& app, const LoadOptions& load);
Command addProbeCommand(CLI::App& app, const LoadOptions& load);
Command addStudyCommand(CLI::App& app, const LoadOptions& load);
Command addDmCommand(CLI::App& app, const LoadOptions& load);
Command addReferenceCommand(CLI::App& app, const LoadOptions& load);
Command addViewCommand(CLI::App& app, const LoadOptions& load);

}  // namespace penumbra::cli
