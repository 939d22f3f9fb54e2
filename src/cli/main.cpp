// penumbra: the command-line program. Thin: parse, run the subcommand, report. The one top-level catch.
#include <tbb/global_control.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cli/commands.h"
#include "core/error.h"
#include "core/log.h"
#include "core/memory.h"

namespace {

/// Every numeric option must hold a number its type can represent: CLI11's range checks let NaN through
/// and its integer conversion saturates on overflow.
void requireRepresentableNumbers(CLI::App& app) {
  static const CLI::Validator kFinite(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0') return "'" + s + "' is not a number";
        if (!std::isfinite(v)) return "'" + s + "' is not a finite number";
        return {};
      },
      "FINITE");
  auto integer = [](auto type) {
    return CLI::Validator(
        [](std::string& s) -> std::string {
          decltype(type) v{};
          const char* end = s.data() + s.size();
          const auto r = std::from_chars(s.data(), end, v);
          if (r.ec == std::errc::result_out_of_range) return "'" + s + "' is out of range";
          if (r.ec != std::errc() || r.ptr != end) return "'" + s + "' is not an integer";
          return {};
        },
        "");
  };
  static const CLI::Validator kInt = integer(int32_t{});
  static const CLI::Validator kUint = integer(uint64_t{});
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name().substr(0, o->get_type_name().find(':'));
    if (type == "FLOAT") o->check(kFinite);
    else if (type == "INT") o->check(kInt);
    else if (type == "UINT") o->check(kUint);
  }
  for (CLI::App* sub : app.get_subcommands({})) requireRepresentableNumbers(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"penumbra: hierarchical radiosity with exact visibility and discontinuity meshes"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "Worker threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  // Global options may follow the subcommand too (`penumbra solve SCENE --memory-limit 4G`)
  app.fallthrough();
  std::string memoryLimit;
  app.add_option("--memory-limit", memoryLimit,
                 "Stop refining (with a warning, outputs still written) when the resident memory passes SIZE: "
                 "bytes, or with a suffix K, M, G, T (KiB, MiB, GiB, TiB), e.g. 4G, 500M")
      ->type_name("SIZE")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            return penumbra::parseByteSize(s) ? std::string()
                                              : "'" + s + "' is not a size (bytes, or a number with K, M, G or T: 4G, 500M)";
          },
          "SIZE"));
  bool quiet = false;
  app.add_flag("--quiet,-q", quiet, "No progress bars or lines and no per-iteration lines (warnings and errors still)");
  penumbra::LoadOptions load;
  app.add_flag("--strict", load.strict,
               "Refuse imperfect input that is otherwise repaired with a warning (repeated vertices, zero-area, "
               "non-planar or self-intersecting faces, undefined materials, a missing mtllib, Kd >= 1)");
  app.add_option("--snap", load.snap,
                 "Along each axis, make vertex coordinates closer than REL x the scene's diagonal equal, so that "
                 "near contacts (1e-12...1e-7 gaps or overlaps) are exact (default 1e-6; 0 turns it off)")
      ->type_name("REL")
      ->check(CLI::NonNegativeNumber);
  const std::vector<penumbra::cli::Command> commands = {
      penumbra::cli::addInfoCommand(app, load),
      penumbra::cli::addRenderCommand(app, load),
      penumbra::cli::addSolveCommand(app, load),
      penumbra::cli::addCompareCommand(app, load),
      penumbra::cli::addProbeCommand(app, load),
      penumbra::cli::addStudyCommand(app, load),
      penumbra::cli::addDmCommand(app, load),
      penumbra::cli::addReferenceCommand(app, load),
      penumbra::cli::addViewCommand(app, load),
  };
  requireRepresentableNumbers(app);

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
  if (!memoryLimit.empty()) penumbra::setMemoryLimitBytes(*penumbra::parseByteSize(memoryLimit));
  if (quiet) penumbra::setProgressMode(penumbra::ProgressMode::kNone);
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
  } catch (const penumbra::OutputError& e) {
    // Not bad input: the input was fine, an output could not be written (a full disk, a read-only folder)
    std::fprintf(stderr, "%s: error: %s\n", e.path().c_str(), e.message().c_str());
    return 3;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra: error: %s\n", e.what());
    return 1;
  }
  return 1;
}
