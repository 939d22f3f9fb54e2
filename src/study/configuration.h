#pragma once
/// The configurations of the investigation (the paper's Table 1): a mesh (quadtree QT, or the
/// discontinuity-mesh hierarchy DM) and a visibility to the light sources (ray casting RT, the exact
/// oracle, backprojections BP). One solver run of a configuration owns everything it builds.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hierarchy/dm_hierarchy.h"
#include "hierarchy/mesh.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/source_visibility.h"

namespace penumbra {
class DiscontinuityMesh;
class ExactVisibility;
}  // namespace penumbra

namespace penumbra {

struct Configuration {
  std::string mesh = "quadtree";   ///< "quadtree" or "dm"
  std::string visibility = "rays"; ///< "rays", "exact" or "bp"
  /// The table name: QT/RT, QT/exact, QT/BP, DM/RT, DM/BP.
  std::string name() const;
  bool operator==(const Configuration&) const = default;
};

/// Parses a table name (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP; case-insensitive). nullopt if unknown.
std::optional<Configuration> parseConfiguration(const std::string& name);

/// Every configuration this build can run, in table order.
std::vector<Configuration> availableConfigurations();

/// True when `c` can run in this build (the discontinuity mesh may not be there yet).
bool isAvailable(const Configuration& c);

/// The exact oracle and the discontinuity mesh of a scene, built once (lazily) and shared by the runs of
/// a study: they do not depend on the solver's parameters. Keeps the DM's build time for t_DM.
class VisibilityCache {
 public:
  VisibilityCache(const Scene& scene, const RayCaster& caster);
  ~VisibilityCache();
  const ExactVisibility& oracle();
  const DiscontinuityMesh& discontinuityMesh();
  double dmSeconds() const { return m_dmSeconds; }

 private:
  const Scene& m_scene;
  const RayCaster& m_caster;
  std::unique_ptr<ExactVisibility> m_oracle;
  std::unique_ptr<DiscontinuityMesh> m_dm;
  double m_dmSeconds = 0;
};

/// One run of a configuration on a scene: the source visibility (with its construction time t_DM for
/// backprojections), the element hierarchy (t_C, N_init) and the solver.
class ConfiguredRun {
 public:
  /// Builds the visibility and the hierarchy (timed). Precondition: isAvailable(config). `scene` and
  /// `caster` must outlive the run.
  /// `hierarchy` tunes the mixed hierarchy (mesh "dm").
  ConfiguredRun(const Scene& scene, const RayCaster& caster, const Configuration& config, SolverOptions options,
                VisibilityCache* shared = nullptr, const DmHierarchyOptions& hierarchy = {});
  ~ConfiguredRun();

  /// Solves; `onIteration` as Solver::run (its time excluded).
  void run(const std::function<void(const IterationRecord&)>& onIteration = {});

  const Configuration& configuration() const { return m_config; }
  Mesh& mesh() { return *m_mesh; }
  const Solver& solver() const { return *m_solver; }
  const SourceVisibility* sources() const { return m_sources; }
  /// The mixed hierarchy's construction figures (mesh "dm"; zeros otherwise).
  const DmHierarchyStats& hierarchyStats() const { return m_hierarchyStats; }
  /// The discontinuity mesh with its backprojections (visibility "bp" or mesh "dm"), else nullptr.
  const DiscontinuityMesh* discontinuityMesh() const { return m_dm; }
  /// t_DM: building the discontinuity mesh and its backprojections (also when a shared cache built it), for
  /// visibility "bp" and for mesh "dm" (DM/RT needs the mesh and its face shades, i.e. the same build).
  double dmSeconds() const { return m_dmSeconds; }
  double hierarchySeconds() const { return m_hierarchySeconds; }  ///< t_C: building the initial hierarchy
  int initialLeaves() const { return m_initialLeaves; }     ///< N_init
  /// T: total time of the run, t_DM + t_C + the solver's total (the paper's T).
  double totalSeconds() const;

 private:
  Configuration m_config;
  std::unique_ptr<VisibilityCache> m_ownCache;
  const DiscontinuityMesh* m_dm = nullptr;
  const SourceVisibility* m_sources = nullptr;
  std::unique_ptr<Mesh> m_mesh;
  std::unique_ptr<Solver> m_solver;
  double m_dmSeconds = 0, m_hierarchySeconds = 0;
  int m_initialLeaves = 0;
  DmHierarchyStats m_hierarchyStats;
};

}  // namespace penumbra
