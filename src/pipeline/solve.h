#pragma once
/// `penumbra solve` as a call: one configuration solved on a scene, and its standard outputs written to a
/// folder (images and mesh pictures per camera, the PLY and glTF leaf meshes, convergence.csv,
/// stats.json; docs/user-guide.md lists them). The command line only parses, validates, calls and reports.
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hierarchy/dm_hierarchy.h"
#include "pipeline/configuration.h"
#include "radiosity/solver.h"
#include "scene/scene.h"

namespace penumbra {

/// The names of SolverOptions::DirectVertices (`--direct-vertices`): "all" (kAll), "dm"
/// (kMarkedAndLinked); nullopt for any other name.
std::string directVerticesName(SolverOptions::DirectVertices d);
std::optional<SolverOptions::DirectVertices> parseDirectVertices(const std::string& name);

/// The scene the solver meshes: `scene` with its receivers split along hidden contact footprints
/// (hierarchy/contact.h) when `split`; one line on stderr says what was split. `inputPolygon` (optional)
/// receives, per polygon of the result, the polygon of `scene` it is part of (the identity without split).
Scene solverScene(Scene scene, bool split, std::vector<int>* inputPolygon = nullptr);

/// The loader's warnings as [{kind, count, file, line, message}] (stats.json's load_warnings, `info --json`).
nlohmann::json warningsJson(const Scene& scene);

/// What `solve` is asked: the configuration, the solver's options (seed and all), the mixed hierarchy's
/// options (mesh dm), and the pictures' sampling.
struct SolveRequest {
  Configuration config;
  SolverOptions solver;
  DmHierarchyOptions hierarchy;
  int samplesPerAxis = 3;  ///< pixel samples per axis of the images (RenderOptions::samplesPerAxis)
  bool luminance = false;  ///< also luminance.png per camera (false colour, cd/m²)
  /// The scene before the contact split, and per polygon of the solved scene the input polygon it is part
  /// of (solverScene's inputPolygon): with visibility bp on a quadtree, the backprojections then come from
  /// the input's discontinuity mesh (VisibilityCache's second constructor; the split scene's own costs
  /// 20× more on desk_chair for the same answers). Null: the solved scene's own DM.
  const Scene* input = nullptr;
  std::vector<int> inputPolygon;
};

/// The figures `solve` reports on its one line.
struct SolveSummary {
  int leaves = 0;
  size_t links = 0;
  long rays = 0;
  size_t iterations = 0;
  bool converged = false, memoryLimited = false;
  double totalSeconds = 0;  ///< T (ConfiguredRun::totalSeconds)
};

/// Solves `request.config` on `scene` (already the solver's scene: solverScene) and writes its standard
/// outputs into `dir` (which must exist): with mesh dm also hierarchy/receiver_<p>.svg (the initial
/// mixed hierarchy of each receiver with shadows) and mesh_initial*.png. Every file is written
/// atomically; a file that cannot be written throws OutputError. The images' seed is the solver's.
SolveSummary solveToFolder(const Scene& scene, const SolveRequest& request, const std::string& dir);

}  // namespace penumbra
