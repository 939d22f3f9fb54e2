// penumbra render SCENE --direct --out DIR (filled in when the render module lands)
#include "cli/commands.h"

namespace penumbra::cli {
Command addRenderCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("render", "Render images of a scene (not yet available)");
  return {sub, []() { return 1; }};
}
}  // namespace penumbra::cli
