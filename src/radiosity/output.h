#pragma once
/// Files describing a solved solution: stats.json, convergence.csv, solution.ply. Each is written to a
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

/// The leaf polygons in scene units as binary little-endian PLY: vertex x y z, float radiosity_r/g/b
/// (interpolated vertex radiosity, W/m²) and uchar red green blue (display colours, tone-mapped with the
/// scene exposure); face vertex_indices with float radiosity_r/g/b (the leaf's own value). Vertices are
/// those of the mesh that leaves use, per polygon, so each polygon's shading is continuous.
void writeSolutionPly(const std::string& path, const Solver& solver, double exposure);

/// Writes `text` to path atomically (temporary file + rename). Throws InputError if it cannot.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace penumbra
