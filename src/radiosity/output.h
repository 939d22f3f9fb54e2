#pragma once
/// Files describing a solved solution: stats.json, convergence.csv. Each is written atomically
/// (core/atomic_file.h); a failure throws OutputError and never leaves half a file.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "radiosity/solver.h"

namespace penumbra {

/// The statistics of a run as JSON: leaves, links (and per class), rays, iterations, converged, time_s
/// (total and per phase), emitted_power and total_power (Σ A·B per channel, W), the options used.
nlohmann::json solverStatsJson(const Solver& solver);

/// One row per iteration: iteration,links,leaves,new_links,rays,sweeps,time_s,max_delta_b.
void writeConvergenceCsv(const std::string& path, const Solver& solver);

}  // namespace penumbra
