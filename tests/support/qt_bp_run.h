#pragma once
// A shipped scene solved QT/BP at its own parameters, with the oracle and the discontinuity mesh kept:
// what the backprojection-against-oracle test and tools/bp_diag both start from.
#include <string>

#include "pipeline/configuration.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "support/built_dm.h"

namespace penumbra {

/// Not copyable or movable: the members refer to each other.
struct QtBpRun {
  explicit QtBpRun(const std::string& name)
      : scene(shippedScene(name)), caster(scene), cache(scene, caster), options(quiet(sceneSolverOptions(scene))),
        run(scene, caster, *parseConfiguration("QT/BP"), options, &cache) {
    run.run();
  }
  QtBpRun(const QtBpRun&) = delete;
  QtBpRun& operator=(const QtBpRun&) = delete;

  Scene scene;
  RayCaster caster;
  VisibilityCache cache;
  SolverOptions options;  ///< the scene's, without progress output
  ConfiguredRun run;

 private:
  static SolverOptions quiet(SolverOptions o) {
    o.progress = false;
    return o;
  }
};

}  // namespace penumbra
