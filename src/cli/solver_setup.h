#pragma once
/// Solver options of a command: command line over the scene file's "solver" block over built-in defaults.
#include <optional>

#include "radiosity/solver.h"
#include "scene/scene.h"

namespace penumbra::cli {

struct SolverOverrides {
  std::optional<double> bfEps, minArea, tolerance;
  std::optional<int> rays, maxIterations;
};

/// The scene's options (sceneSolverOptions) with the command line's overrides.
inline SolverOptions solverOptionsFor(const Scene& scene, const SolverOverrides& o) {
  SolverOptions s = sceneSolverOptions(scene);
  s.bfEps = o.bfEps.value_or(s.bfEps);
  s.minArea = o.minArea.value_or(s.minArea);
  s.rays = o.rays.value_or(s.rays);
  s.maxIterations = o.maxIterations.value_or(s.maxIterations);
  s.tolerance = o.tolerance.value_or(s.tolerance);
  return s;
}

}  // namespace penumbra::cli
