#pragma once
/// Solver options of a command: command line over the scene file's "solver" block over built-in defaults.
#include <optional>
#include <string>

#include "radiosity/solver.h"
#include "scene/scene.h"

namespace penumbra::cli {

struct SolverOverrides {
  std::optional<double> bfEps, srcEps, minArea, tolerance;
  std::optional<int> rays, maxIterations;
  std::string clustering = "off";  ///< --clustering on|off (SolverOptions::clustering)
  std::string clusterRefine = "bound";  ///< --cluster-refine bound|estimate (SolverOptions::clusterRefinement)
  std::string clusterBound = "oriented";  ///< --cluster-bound sphere|oriented (SolverOptions::clusterBound)
  std::string srcRefine = "power";  ///< SolverOptions::SourceRefinement by name (CLI11 checks it)
};

/// The scene's options (sceneSolverOptions) with the command line's overrides.
inline SolverOptions solverOptionsFor(const Scene& scene, const SolverOverrides& o) {
  SolverOptions s = sceneSolverOptions(scene);
  s.bfEps = o.bfEps.value_or(s.bfEps);
  s.srcEps = o.srcEps.value_or(s.srcEps);
  s.sourceRefinement = parseSourceRefinement(o.srcRefine).value_or(SolverOptions::SourceRefinement::kPower);
  s.minArea = o.minArea.value_or(s.minArea);
  s.rays = o.rays.value_or(s.rays);
  s.maxIterations = o.maxIterations.value_or(s.maxIterations);
  s.tolerance = o.tolerance.value_or(s.tolerance);
  s.clustering = o.clustering == "on";
  s.clusterRefinement = o.clusterRefine == "estimate" ? SolverOptions::ClusterRefinement::kEstimate
                                                      : SolverOptions::ClusterRefinement::kBound;
  s.clusterBound = o.clusterBound == "sphere" ? SolverOptions::ClusterBound::kSphere : SolverOptions::ClusterBound::kOriented;
  return s;
}

}  // namespace penumbra::cli
