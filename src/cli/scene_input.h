#pragma once
/// Loading the scene of a command: the global --strict option, the loader's warnings on stderr (one
/// line per kind) and as JSON for info and stats.json.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "hierarchy/contact.h"
#include "scene/scene.h"

namespace penumbra::cli {

/// loadScene, then each warning as one line "file:line: warning: ..." on stderr when `report`.
inline Scene loadInput(const std::string& path, const LoadOptions& options, bool report = true) {
  Scene scene = loadScene(path, options);
  if (report)
    for (const LoadWarning& w : scene.warnings) std::fprintf(stderr, "%s\n", w.text().c_str());
  return scene;
}

/// The scene the solver meshes: `scene` with its receivers split along hidden contact footprints
/// (hierarchy/contact.h) unless `split` is false; one line on stderr says what was split.
inline Scene solverScene(Scene scene, bool split) {
  if (!split) return scene;
  ContactSplitStats st;
  Scene out = splitContactFootprints(scene, {}, &st);
  if (st.receiversSplit > 0)
    std::fprintf(stderr, "penumbra: contact: %d receivers split along %d hidden footprints (%zu polygons for the solver)\n",
                 st.receiversSplit, st.footprints, out.polygons.size());
  return out;
}

/// The warnings as [{kind, count, file, line, message}].
inline nlohmann::json warningsJson(const Scene& scene) {
  nlohmann::json a = nlohmann::json::array();
  for (const LoadWarning& w : scene.warnings)
    a.push_back({{"kind", w.kind}, {"count", w.count}, {"file", w.file}, {"line", w.line}, {"message", w.message}});
  return a;
}

}  // namespace penumbra::cli
