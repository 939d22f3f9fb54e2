#pragma once
/// The configurations of the investigation (the paper's Table 1): a mesh (quadtree QT, or the
/// discontinuity-mesh hierarchy DM) and a visibility to the light sources (ray casting RT, the exact
/// oracle, backprojections BP). One solver run of a configuration owns everything it builds.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hierarchy/dm_hierarchy.h"
#include "hierarchy/mesh.h"
#include "radiosity/link_estimator.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "visibility/source_visibility.h"

namespace penumbra {
class DiscontinuityMesh;
class ExactVisibility;
class RayVisibility;
}  // namespace penumbra

namespace penumbra {

/// The element mesh (`--mesh`): regular quadtrees on every polygon (QT), or the mixed hierarchy of the
/// complete discontinuity mesh (DM, docs/algorithms.md).
enum class MeshChoice : uint8_t { kQuadtree, kDm };
/// The visibility of the light sources (`--visibility`): ray casting (RT), the exact oracle, or the
/// backprojections of the complete discontinuity mesh (BP).
enum class VisibilityChoice : uint8_t { kRays, kExact, kBp };

/// The command-line names ("quadtree", "dm"; "rays", "exact", "bp"), and the choice a name means
/// (nullopt if none). These tables are the only place the names are spelled.
std::string meshName(MeshChoice m);
std::string visibilityName(VisibilityChoice v);
std::optional<MeshChoice> parseMeshChoice(const std::string& name);
std::optional<VisibilityChoice> parseVisibilityChoice(const std::string& name);
/// Every name, in enum order (for the command line's validation and help).
std::vector<std::string> meshNames();
std::vector<std::string> visibilityNames();

struct Configuration {
  MeshChoice mesh = MeshChoice::kQuadtree;
  VisibilityChoice visibility = VisibilityChoice::kRays;
  /// The table name: QT/RT, QT/exact, QT/BP, DM/RT, DM/BP (DM/exact also runs).
  std::string name() const;
  bool operator==(const Configuration&) const = default;
};

/// Parses a table name (QT/RT, QT/exact, QT/BP, DM/RT, DM/BP, DM/exact; case-insensitive). nullopt if
/// unknown.
std::optional<Configuration> parseConfiguration(const std::string& name);

/// The configurations of the paper's table, in table order: QT/RT, QT/exact, QT/BP, DM/RT, DM/BP.
std::vector<Configuration> tableConfigurations();

class SplitSceneBackprojections;

/// The exact oracle and the discontinuity mesh of a scene, built once (lazily) and shared by the runs of
/// a study: they do not depend on the solver's parameters. Keeps the DM's build time for t_DM.
class VisibilityCache {
 public:
  VisibilityCache(const Scene& scene, const RayCaster& caster);
  /// The cache of a contact-split scene (solverScene) whose backprojections come from the discontinuity
  /// mesh of the scene before the split, held by `input` (which must outlive this cache; the DM rows that
  /// mesh the input share it): `inputPolygon[p]` is the input polygon that polygon p is part of
  /// (splitContactFootprints). The split adds no discontinuity of the light (the pieces tile each input
  /// polygon in its plane), but the split scene's own DM treats every split line as an occluder edge:
  /// desk_chair 11 182 arrangement faces before the merge of equal structures against the input's 1 680,
  /// EEE triples 18 170 against 1 601, t_DM 19.5 s against 0.83 s (docs/results.md, issue 14 session 16).
  /// A point within the weld tolerance of a split piece's boundary goes to this scene's oracle, as the
  /// split scene's own DM sends its receivers' boundary points there. When the map does not fit the scene
  /// or the split changed a light source, the scene's own DM is built as by the first constructor
  /// (mapped() false).
  VisibilityCache(const Scene& scene, const RayCaster& caster, VisibilityCache& input, std::vector<int> inputPolygon);
  ~VisibilityCache();
  const ExactVisibility& oracle();
  /// The discontinuity mesh the backprojections evaluate: this scene's, or the input's when mapped().
  const DiscontinuityMesh& discontinuityMesh();
  /// The exact point visibility of the light sources that `v` means: the oracle (kExact), the
  /// backprojections of the discontinuity mesh (kBp, built on first use; mapped to the input's DM when
  /// mapped()), nullptr for kRays (links then cast rays between the elements). The one place a
  /// visibility choice becomes an object.
  const SourceVisibility* exactSources(VisibilityChoice v);
  /// The point visibility of the light sources for probing points: exactSources(v), or for kRays a
  /// RayVisibility casting raysPerAxis² shadow rays per light (built on first use, for that raysPerAxis).
  const SourceVisibility& pointSources(VisibilityChoice v, int raysPerAxis);
  /// t_DM: the build of discontinuityMesh() (the input's when mapped(), built once for both caches)
  double dmSeconds() const;
  /// The backprojections come from the input scene's discontinuity mesh (the second constructor, with a
  /// map that fits).
  bool mapped() const { return m_input != nullptr; }
  /// Queries (mapped() only) within the weld tolerance of a split piece's boundary, answered by this
  /// scene's oracle.
  uint64_t splitBoundaryQueries() const;

 private:
  const Scene& m_scene;
  const RayCaster& m_caster;
  VisibilityCache* m_input = nullptr;
  std::vector<int> m_inputPolygon;
  std::unique_ptr<ExactVisibility> m_oracle;
  std::unique_ptr<DiscontinuityMesh> m_dm;
  std::unique_ptr<SplitSceneBackprojections> m_mapped;
  std::unique_ptr<RayVisibility> m_rays;
  int m_raysPerAxis = 0;
  double m_dmSeconds = 0;
};

/// One run of a configuration on a scene: the source visibility (with its construction time t_DM for
/// backprojections), the element hierarchy (t_C, N_init), the solver's link estimator and the solver.
/// The one factory of the 2×2: the mesh and visibility choices become objects here and nowhere else.
class ConfiguredRun {
 public:
  /// Builds the visibility and the hierarchy (timed). `scene` and `caster` must outlive the run.
  /// `hierarchy` tunes the mixed hierarchy (MeshChoice::kDm). With
  /// SolverOptions::DirectVertices::kMarkedAndLinked the marked vertices are the vertices of the initial
  /// discontinuity-mesh triangles (Mesh::isDmVertex; none on a quadtree).
  ConfiguredRun(const Scene& scene, const RayCaster& caster, const Configuration& config, SolverOptions options,
                VisibilityCache* shared = nullptr, const DmHierarchyOptions& hierarchy = {});
  ~ConfiguredRun();

  /// Solves; `onIteration` as Solver::run (its time excluded).
  void run(const std::function<void(const IterationRecord&)>& onIteration = {});

  const Configuration& configuration() const { return m_config; }
  Mesh& mesh() { return *m_mesh; }
  const Solver& solver() const { return *m_solver; }
  /// The exact point visibility of the sources (visibility exact or bp), else nullptr.
  const SourceVisibility* sources() const { return m_sources; }
  /// The mixed hierarchy's construction figures (mesh dm; zeros otherwise).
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
  std::unique_ptr<LinkEstimator> m_links;
  std::unique_ptr<Solver> m_solver;
  double m_dmSeconds = 0, m_hierarchySeconds = 0;
  int m_initialLeaves = 0;
  DmHierarchyStats m_hierarchyStats;
};

}  // namespace penumbra
