#pragma once
/// Files describing a solved solution: stats.json, convergence.csv. Each is written to a
/// temporary file and renamed, so that a failure never leaves half a file.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "radiosity/solver.h"

namespace penumbra {

/// The statistics of a run as JSON: leaves, links (and per class), rays, iterations, converged, time_s
/// (total and per phase), emitted_power and total_power (Σ A·B per channel, W), the options used.
nlohmann::json solverStatsJson(const Solver& solver);

/// One row per iteration: iteration,links,leaves,new_links,rays,sweeps,time_s,max_delta_b.
void writeConvergenceCsv(const std::string& path, const Solver& solver);

/// Writes `text` to path atomically (temporary file + rename). Throws InputError if it cannot.
void writeTextFile(const std::string& path, const std::string& text);

/// Writes `bytes` to path atomically (temporary file + rename). Throws InputError if it cannot.
void writeBinaryFile(const std::string& path, const std::string& bytes);

}  // namespace penumbra
