#pragma once
/// Loading the scene of a command: the global --strict option, the loader's warnings on stderr (one
/// line per kind; as JSON: pipeline/solve.h's warningsJson).
#include <cstdio>
#include <string>

#include "scene/scene.h"

namespace penumbra::cli {

/// loadScene, then each warning as one line "file:line: warning: ..." on stderr when `report`.
inline Scene loadInput(const std::string& path, const LoadOptions& options, bool report = true) {
  Scene scene = loadScene(path, options);
  if (report)
    for (const LoadWarning& w : scene.warnings) std::fprintf(stderr, "%s\n", w.text().c_str());
  return scene;
}

}  // namespace penumbra::cli
