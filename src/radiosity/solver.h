#pragma once
/// Hierarchical radiosity (Hanrahan, Salzman & Aupperle 1991) on a Mesh: links with form-factor
/// estimates, BF refinement with a minimum area, gather, push/pull, and the refine/solve iterations.
/// docs/algorithms.md describes the algorithm as implemented; the formulas are quoted below.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/memory.h"
#include "core/rgb.h"
#include "hierarchy/mesh.h"
#include "radiosity/clusters.h"
#include "radiosity/link.h"
#include "radiosity/link_estimator.h"
#include "raycast/ray_caster.h"

namespace penumbra {

struct SolverOptions {
  /// ε_BF: a link p←q is refined while max_channel(B_q) · F_pq · A_p ≥ bfEps: the power the link
  /// carries (W; "the mutual form factor multiplied by the power on the link", the paper §4.4). It
  /// shrinks whichever element is split, so it also works when the source is kept whole.
  double bfEps = 1e-3;
  /// ε_src: links that leave a light source q are judged by their own threshold, relative to the
  /// source: link p←q is refined while the power it carries (or, with SourceRefinement::kIrradiance, the
  /// power its interpolation misplaces) is at least srcEps × Φ, Φ = Σ_lights max_c(Ke) × A the scene's
  /// emitted power (for one light: while p receives at least that fraction of its power). Scale-free (areas, distances and
  /// emission cancel), independent of ε_BF, which then governs the links between reflectors only.
  /// ≤ 0: source links are judged by bfEps like every link (the solver before issue 14; tests and the
  /// study's reference use it). sceneSolverOptions sets 2e-4 (docs/algorithms.md, "Refinement").
  double srcEps = 0;
  /// What a link from a light source is refined on (with srcEps > 0).
  /// kPower: the power it carries, max_c(B_q) F_pq A_p (the paper's BF, with the visibility factor).
  /// kIrradiance (the paper §4.4's proposal; needs an estimator with exact point visibility, else it
  /// falls back to kPower): the power misplaced by interpolating the exact irradiance over the receiver,
  /// A_p max_c(B_q) × mean_k |F(x_k) − Σ_i w_i(x_k) F(v_i)| over irradianceGrid² interior points x_k,
  /// F the exact point-to-visible-source factors, v_i the element's corners, w_i its bilinear /
  /// barycentric weights; links proven occluded (the shaft) are never refined, links proven unoccluded
  /// only where the irradiance is not linear. Elements without corners (clusters) use kPower.
  enum class SourceRefinement : uint8_t { kPower, kIrradiance };
  SourceRefinement sourceRefinement = SourceRefinement::kPower;
  /// Interior points per axis of the irradiance criterion (kIrradiance).
  int irradianceGrid = 3;
  /// Visibility factor (after Hanrahan et al. 1991): a *partial* link is judged on
  /// B_q · A_p · (F + v·(F_unoccluded − F)), so that v = 1 refines shadow boundaries as if the link were
  /// unoccluded (the error a partial link can make), v = 0 is plain BF.
  double visibilityFactor = 1.0;
  /// A ray-cast partial link's form factor is its unoccluded estimate × the visible fraction of the
  /// form factor, Σ K_k V_k / Σ K_k over its shadow rays, K_k = cosθ_x cosθ_y / r² of the ray's pair.
  /// false: Σ F(x_k → q) V_k / N, which weighs the rays' visibility by area over the source, so a source
  /// whose near (high-kernel) part is hidden looked too visible and one whose far part is hidden too
  /// dark (the drawer front under the desk's overhang: −2 %, docs/results.md).
  bool kernelVisibility = true;
  /// Links from a source q with children gather Σ_n w_n B_n over a frontier of q's subtree (its leaves,
  /// or the deepest level of at most this many nodes), w_n ∝ A_n F(centroid_n → p), instead of q's mean
  /// B_q: the power a link carries is ∫_q B(y) F(y → p) dy, and B_q · F̄ misses the covariance of B and F
  /// over q, which made a closed box lose up to 0.9 % of its power (docs/results.md, "Energy balance").
  /// 0: the plain mean (Hanrahan et al. 1991).
  int sourceFrontier = 16;
  /// Links whose bound A_p F_pq max_c |B_c − B_q| (W) is below sourceFrontierEps · bfEps gather the plain
  /// mean (their error is negligible; it saves the weights' cost on most links). 1e-2 (1e-3 before issue
  /// 15's session 15): on the 1 074-polygon office with a light per desk 55 % fewer frontiers, −28 % peak
  /// memory, and the closed office's power as close to Φ/(1 − ρ) (119.524 W against 119.508 of 120); at
  /// 1e-1 the closed box of ClosedBoxEnergyBalanceAtEveryBfEps loses 0.9 %, at 1e-2 0.06 % at most.
  double sourceFrontierEps = 1e-2;
  /// A_ε: elements are split only while their children would be at least this large (scene units²).
  double minArea = 1e-3;
  /// Near pairs of elements (centroid distance² < 2 (A_p + A_q)) and links with a light within
  /// lightGridReach estimate their unoccluded form factor with nearPoints × nearPoints more Lambert points
  /// per element (no rays; the rays then give the visible fraction only). 0: the rays' N points alone.
  int nearPoints = 8;
  /// Links with a light take the nearPoints grid while their centroid distance² < lightGridReach ×
  /// (A_p + A_q), i.e. within 8 √(A_p + A_q) at 64. Farther the integrand is smooth over both elements:
  /// on the 1 074-polygon office with a light per desk the grid moved those links' unoccluded estimate by
  /// 0.11 % (median), 0.7 % (99th percentile), 5 % at most, while those links were 77 % of the grids
  /// computed (docs/results.md, "Scale"). ∞: every link with a light (before session 9).
  double lightGridReach = 64;
  /// Pairs of elements each wholly in front of the other's plane (F(x → q) smooth over p: nothing to clip,
  /// no kink where x crosses q's plane) estimate their unoccluded part by a midpoint product rule of
  /// m × m Lambert points per element instead of the rays' N jittered points and the nearPoints grid:
  /// m = 2 from (A_p + A_q)·16 in centroid distance², 3 nearer, 4 for links with a light within
  /// lightGridReach, 6 for near pairs (RayLinks::midpointSide). On the 1 074-polygon office its median
  /// error against a 48 × 48 rule was 2–6 × lower than theirs and its 99th percentile 2–3 × lower, at
  /// 8–72 point form factors per link instead of 32–160 (docs/results.md, "Session 13"). Needs
  /// kernelVisibility (the rays then give only the visible fraction). false: every pair as the others.
  bool midpointRule = true;
  /// Display vertices gather their reflected light at the vertex (Solver::vertexGather) instead of
  /// averaging their leaves' constants (which extrapolates half a leaf at polygon boundaries).
  bool vertexGather = true;
  /// Shadow rays per link (jittered stratified pairs of points on the two elements).
  int rays = 16;
  /// Refine/solve iterations at most; the run converges earlier when an iteration adds no link.
  int maxIterations = 12;
  /// τ: the solve of each iteration stops when max |ΔB| ≤ τ · max (B − E) over the leaves and channels:
  /// the change of a sweep against the largest reflected radiosity (the emitters' own Ke excluded).
  double tolerance = 1e-3;
  /// Cap on the gather/push-pull sweeps of one solve.
  int maxSweeps = 500;
  /// Volume clusters above the input polygons (radiosity/clusters.h; docs/algorithms.md, "Clustering"):
  /// the initial link is the self-link of the root cluster, opened wherever the power a node pair can
  /// carry (its bound Φ_source Ω/π) reaches bfEps; pairs below stay cluster links, pairs of polygons
  /// become the ordinary element links. false (default): every facing pair of input polygons is linked.
  bool clustering = false;
  /// How a cluster distributes what it receives over its polygons (the power is the same either way):
  /// true: in proportion to (1 − a)/4 + a cos⁺(n · ω), ω the power-weighted mean direction of its
  /// incoming cluster links and a ∈ [0, 1] the length of that mean (1: light from one direction, 0: from
  /// all sides alike); false: isotropic, every polygon the cluster's mean irradiance.
  bool clusterOrientation = false;
  /// What decides whether a cluster pair (a, b) opens (with clustering). kEstimate: a pair whose
  /// bound Φ_b Ω/π reaches bfEps is estimated (its transfer, `rays` shadow-ray pairs) and stays one
  /// cluster link while the power it carries by that estimate, Φ_b · transfer · A_a, is below bfEps, as
  /// an element link stays unrefined below it; pairs whose bounding spheres overlap always open (the
  /// kernel is singular there and a few samples say little); a kept link reopens at 2 bfEps. kBound
  /// (default): open whenever the bound reaches bfEps (cosines and visibility ignored; opens far more
  /// pairs). kEstimate made books' image 2.2 (8-bit RMS) different from kBound's (docs/results.md, Scale).
  enum class ClusterRefinement : uint8_t { kBound, kEstimate };
  ClusterRefinement clusterRefinement = ClusterRefinement::kBound;
  /// The bound a cluster pair is judged on (kBound, and kEstimate's first test). kSphere: Φ_b Ω/π
  /// (ClusterTree::transferBound). kOriented: with the normal cones of both nodes and the receiver's area
  /// (ClusterTree::orientedTransferBound), never above the sphere's: a light facing down no longer opens
  /// the ceiling beside it or far cells seen at grazing angles.
  enum class ClusterBound : uint8_t { kSphere, kOriented };
  ClusterBound clusterBound = ClusterBound::kOriented;
  uint64_t seed = 1;
  bool progress = true;  ///< progress on stderr (per-iteration lines, bars of long phases; core/log.h)
  /// Stop refining when the process's resident memory passes this many bytes (core/memory.h
  /// MemoryBudget, read every 1024 element splits and at every generation and iteration): no new
  /// elements or links; the links already estimated are kept, the iteration's solve (gather and
  /// push/pull) runs to the end and the run stops with SolverStats::memoryLimited. The limit is soft:
  /// what one refinement generation has already produced is finished. 0: the process-wide
  /// memoryLimitBytes() (`--memory-limit`), itself 0 when there is none.
  uint64_t memoryLimitBytes = 0;

  /// Points per receiver element in the quadrature of links to a light source (SourceVisibilityLinks).
  int sourceQuadrature = 4;
  /// With a link estimator that has exact point visibility (LinkEstimator::pointVisibility: the oracle,
  /// the backprojections): evaluate the exact direct irradiance at every leaf vertex (the paper, §4.3);
  /// display vertices show their own exact value (plus the interpolated indirect light).
  bool directAtVertices = true;
  /// With directAtVertices, what a leaf's own (constant) direct irradiance is — it is what the leaf
  /// reflects to the rest of the scene. false (default): the exact link quadrature, pushed down as usual.
  /// true: the mean of its corners' exact values, skipping the push of the sources (the paper's
  /// variant; on coarse leaves four corners misjudge the mean, e.g. a wall whose top corners see
  /// nothing of a ceiling light — measured in docs/results.md).
  bool vertexMeanLeaves = false;
  /// With directAtVertices, which vertices get the exact direct irradiance. kAll (default; the paper
  /// does so): every leaf vertex. kMarkedAndLinked: the vertices marked in `markedVertices` and the
  /// vertices of leaves that have a link of their own to a light source; the other vertices interpolate
  /// the direct light like the indirect (area-weighted mean of their leaves).
  enum class DirectVertices : uint8_t { kAll, kMarkedAndLinked };
  DirectVertices directVertices = DirectVertices::kAll;
  /// Per mesh vertex (shorter: the rest unmarked), for kMarkedAndLinked. study::ConfiguredRun marks the
  /// vertices of the initial discontinuity-mesh triangles (`solve --direct-vertices dm`).
  std::vector<uint8_t> markedVertices;
};

/// The options a scene suggests (its JSON "solver" block) over the built-in defaults: ε_BF = 2e-4 × the
/// emitted power Σ A·Ke (the threshold is on the power a link carries, so relative to the sources it is
/// scale-free), ε_src = the scene's src_eps, else the scene's bf_eps / Σ A·Ke (a fraction of each
/// emitted power: a shipped scene's source links refine at its own parameters as before), else 2e-4,
/// A_ε = the largest polygon's area / 4096 (six quadtree levels on it), 16 rays, 12 iterations, τ = 1e-3.
SolverOptions sceneSolverOptions(const Scene& scene);
/// The default ε_src of sceneSolverOptions (a fraction of the emitted power).
inline constexpr double kDefaultSrcEps = 2e-4;
/// The command-line names of SolverOptions::SourceRefinement ("power", "irradiance"), and the choice a
/// name means (nullopt if none).
std::string sourceRefinementName(SolverOptions::SourceRefinement r);
std::optional<SolverOptions::SourceRefinement> parseSourceRefinement(const std::string& name);

struct IterationRecord {
  int iteration = 0;
  long links = 0;
  long leaves = 0;
  long newLinks = 0;       ///< links created by refinement in this iteration (cluster links included)
  long clusterLinks = 0;   ///< cluster links (SolverOptions::clustering), not counted in `links`
  long rays = 0;           ///< shadow rays cast in this iteration
  int sweeps = 0;          ///< gather/push-pull sweeps of the solve
  double maxDeltaB = 0;    ///< max |ΔB| of the last sweep (W/m²)
  double refineSeconds = 0;
  double solveSeconds = 0;
  double seconds = 0;      ///< wall time since the start of the run
};

struct SolverStats {
  std::vector<IterationRecord> iterations;
  bool converged = false;
  double linkSeconds = 0;    ///< initial linking
  double refineSeconds = 0;
  double solveSeconds = 0;
  double totalSeconds = 0;
  double invariantSeconds = 0;  ///< checkInvariants after the run (the display vertex gather), not in totalSeconds
  long rays = 0;
  long sourceEvaluations = 0;  ///< SourceVisibility::evaluate calls (link quadrature + vertices)
  double directSeconds = 0;    ///< time spent evaluating the direct irradiance at vertices
  uint64_t memoryLimitBytes = 0;  ///< the limit the run obeyed (0: none; SolverOptions::memoryLimitBytes)
  bool memoryLimited = false;     ///< refinement stopped at the memory limit
  int memoryLimitedIteration = 0; ///< the iteration whose refinement stopped (memoryLimited)
  double residentAtLimitMiB = 0;  ///< the resident size that passed the limit (MiB)
};

/// The physical invariants of a solution (Solver::invariants), checked after every run and reported in
/// stats.json: every radiosity (leaf values and the interpolated vertex values) finite and ≥ 0, and the
/// power Σ_leaves A·B per channel within [Σ A·E, Σ A·E / (1 − ρ_max)]: B ≥ E on emitters and ≥ 0
/// elsewhere gives the lower bound; a closed scene of reflectance ρ_max reflects the geometric series,
/// the upper bound. kPowerSlack (relative) allows for the form factors being estimates: a closed box
/// (which sits on the upper bound) balances its energy to 0.05 % at ε_BF 1e-2…1e-4 (tests/radiosity,
/// ClosedBoxEnergyBalanceAtEveryBfEps), so 1e-3 is the documented accuracy of that balance.
struct SolutionInvariants {
  static constexpr double kPowerSlack = 1e-3;
  double minRadiosity = 0;   ///< over leaves and vertices, every channel (W/m²)
  long nonFinite = 0;        ///< leaf or vertex values that are NaN or infinite
  Rgb power, emitted;        ///< Σ A·B over the leaves, Σ A·E (W)
  double rhoMax = 0;         ///< the largest reflectance of any channel of any polygon
  std::vector<std::string> violations;  ///< human-readable, empty when all hold
  bool ok() const { return violations.empty(); }
};

class Solver {
 public:
  /// Links by ray casting (RayLinks over `caster`). `mesh` must outlive the solver; the solver subdivides it.
  Solver(Mesh& mesh, const RayCaster& caster, SolverOptions options);
  /// Links by `links`, an estimator built on `mesh` (study::ConfiguredRun makes one per configuration).
  /// Both must outlive the solver.
  Solver(Mesh& mesh, const LinkEstimator& links, SolverOptions options);

  /// Runs initial linking and the refine/solve iterations. `onIteration` (optional) is called after each
  /// iteration, e.g. to render the intermediate solution; its time is excluded from the statistics.
  void run(const std::function<void(const IterationRecord&)>& onIteration = {});

  const Mesh& mesh() const { return m_mesh; }
  const SolverStats& stats() const { return m_stats; }
  const SolverOptions& options() const { return m_options; }
  const std::vector<Link>& links() const { return m_links; }
  /// The links between clusters (SolverOptions::clustering; empty otherwise) and the tree they link.
  const std::vector<ClusterLink>& clusterLinks() const { return m_clusterLinks; }
  const ClusterTree* clusterTree() const { return m_tree.get(); }
  /// Per polygon: the irradiance (W/m²) its root receives over cluster links, from reflected light and
  /// from the sources' emission (both zero without clustering).
  Rgb clusterIrradiance(int polygon, bool reflectedOnly) const;
  const LinkEstimator& linkEstimator() const { return *m_estimator; }

  /// Radiosity of element e (W/m²): leaves their own, inner nodes the area-weighted mean of children.
  const Rgb& radiosity(int e) const { return m_radiosity[e]; }
  /// Radiosity at every mesh vertex for display (the emission, the reflected light gathered at the vertex,
  /// see vertexGather, and with exact direct at vertices ρ × its exact direct irradiance). T-vertices
  /// (midpoints on an unsplit neighbour's edge) are vertices of both leaves' boundaries and get their own
  /// value like any vertex; radiosityAt interpolates over the boundary with mean value coordinates
  /// (Mesh::boundaryWeights), so shading has no cracks. Indexed by Mesh vertex.
  std::vector<Rgb> vertexRadiosity() const;
  /// Per mesh vertex: the reflected light gathered at the vertex itself, ρ Σ_links F_k(x) b_k over the
  /// links of the leaves around it and their ancestors (F(x → q) for unoccluded links, the link's mean F
  /// for partial ones), area-weighted over those leaves. With reflectorsOnly (or exact direct at vertices) the light
  /// sources' emission is left out: the interreflected part. O(leaf vertices × links above them).
  std::vector<Rgb> vertexGather(bool reflectorsOnly) const;
  /// Interpolated radiosity at point p of polygon `polygon`.
  Rgb radiosityAt(int polygon, const Vec3& p, const std::vector<Rgb>& vertexValues) const;

  /// Per element: the irradiance (W/m²) it gathers over its own links from reflected light only (the
  /// emission of light sources excluded, their reflection included): the interreflected light. The indirect irradiance of a leaf is the sum over it and its ancestors.
  std::vector<Rgb> gatheredFromReflectors() const;
  /// Indirect irradiance at point p of polygon `polygon` (constant over the leaf containing p), from
  /// gatheredFromReflectors().
  Rgb indirectIrradianceAt(int polygon, const Vec3& p, const std::vector<Rgb>& gathered) const;

  /// Σ_leaves A·B (W), per channel, and Σ over emitters of A·Ke.
  Rgb totalPower() const;
  Rgb emittedPower() const;
  /// The SolutionInvariants of the solution, checked once at the end of run().
  const SolutionInvariants& invariants() const { return m_invariants; }
  long linkCount(LinkClass c) const;
  /// The radiosity link k (of links()) gathers: its source's B, or the weighted frontier mean
  /// (SolverOptions::sourceFrontier).
  Rgb gatheredRadiosity(size_t k) const;

  /// The estimate of link receiver ← source, as refinement computes it (LinkEstimator::estimate).
  /// Adds the shadow rays cast to *rays and the SourceVisibility evaluations to *evaluations.
  Link estimate(int receiver, int source, long* rays = nullptr, long* evaluations = nullptr) const;

  /// Exact direct irradiance (W/m²) at mesh vertex v from all light sources, when directAtVertices
  /// computed it (zero otherwise).
  const Rgb& vertexDirect(int v) const { return m_vertexDirect[v]; }

 private:
  Solver(Mesh& mesh, std::unique_ptr<LinkEstimator> own, SolverOptions options);  ///< owns `own` (may be null)
  void initialLinks();
  /// Cluster linking: decides each node pair of `pending` (and those they open into), round by round:
  /// self pairs open into their children's four pairs, pairs that carry bfEps or more
  /// (SolverOptions::clusterRefinement) open the larger node, pairs of
  /// two polygons go to `elementPairs` (root ids, when they face each other), the rest become cluster
  /// links, appended to m_clusterLinks with their transfer estimated. Returns the cluster links made.
  /// With openGiven the pairs of `pending` are opened without a test (refine's reopened links).
  long openClusterPairs(std::vector<std::pair<int, int>> pending, std::vector<std::pair<int, int>>& elementPairs,
                        bool openGiven = false);
  /// The power cluster link receiver ← source carries (W): max_c of (Φ_reflected · transfer +
  /// Φ_emitted · transferEmitted) · A_receiver (ClusterLink).
  double clusterLinkPower(int receiver, int source, double transfer, double transferEmitted) const;
  /// The most power (W) cluster node source can send onto node receiver (SolverOptions::clusterBound).
  double clusterPowerBound(int receiver, int source) const;
  /// True when cluster link l stays one link with the current node powers (SolverOptions::clusterRefinement).
  bool clusterLinkStays(const ClusterLink& l) const;
  /// Per cluster node: Σ A (B − E) and Σ A E over its polygons, from the roots' current radiosity.
  void updateNodePower();
  long refine();   ///< one refinement pass over all links with the current B; returns new links
  IterationRecord solve();
  bool wantsRefinement(const Link& l) const;
  /// wantsRefinement with the threshold raised by kSplitMargin: a provisional estimate that passes this
  /// would pass wantsRefinement with the full estimate too (LinkEstimator::estimateOrSplit).
  bool surelySplits(const Link& l) const;
  bool canSplit(int e) const;
  /// True for an element straddling a hidden contact footprint (Mesh::straddlesFootprint): links that
  /// gather on it are split, on its side, whatever they carry.
  bool straddles(int e) const;
  /// The same for links that shoot from it (Mesh::straddlesAsSource).
  bool straddlesAsSource(int e) const;
  /// True when link l must be split on its source's side for the source straddling a footprint: every
  /// link of a straddling source, or with its hidden share set (Mesh::hiddenShare, FootprintLinks::kPower)
  /// those for which h × the power the link carries is at least `margin` × ε_BF.
  bool splitsStraddlingSource(const Link& l, double margin = 1) const;
  bool isLightElement(int e) const { return m_isLight[m_mesh.element(e).polygon]; }
  void updateVertexDirect();
  /// Sets Link::frontier of the current links, computing weights where needed (see sourceFrontier).
  void updateSourceWeights();
  SolutionInvariants checkInvariants() const;  ///< O(elements + vertices)
  bool directMode() const { return m_estimator->pointVisibility() && m_options.directAtVertices; }

  Mesh& m_mesh;
  std::unique_ptr<LinkEstimator> m_ownEstimator;  ///< RayLinks, when constructed with a RayCaster
  const LinkEstimator* m_estimator;  ///< never null after construction
  SolverOptions m_options;
  std::vector<Link> m_links;
  std::vector<Rgb> m_radiosity;   ///< per element
  std::vector<Rgb> m_gathered;    ///< per element, irradiance gathered over its own links
  std::vector<Rgb> m_emission;    ///< per polygon
  std::vector<Rgb> m_reflectance; ///< per polygon
  std::vector<bool> m_isLight;    ///< per polygon
  std::vector<double> m_sourcePower;  ///< per polygon: Φ = max_c(Ke) × A (W), zero for non-emitters
  std::vector<Rgb> m_vertexDirect;     ///< per mesh vertex: exact direct irradiance (directAtVertices)
  std::vector<uint8_t> m_vertexDone;   ///< per mesh vertex: m_vertexDirect computed (exactly)
  std::vector<Rgb> m_leafDirect;       ///< per element: the leaf's direct irradiance (see vertexMeanLeaves)
  std::vector<Rgb> m_gatheredDirect;   ///< per element: irradiance gathered from the sources' emission
  /// The links' source frontiers in one pool, rebuilt by every updateSourceWeights (a frontier that is no
  /// longer used is gone, one still used is copied over): frontier f (Link::frontier) is the parts
  /// m_frontierNodes[i] of the link's source with their shares m_frontierWeights[i] of its form factor
  /// (summing to 1 to float precision, about 1e-7), i in [m_frontierStart[f], m_frontierStart[f + 1]).
  /// Floats: 8 bytes per entry instead of 12 (the pool is a tenth of a large solve's memory, and twice
  /// that while it is rebuilt; docs/results.md, "Session 16").
  std::vector<size_t> m_frontierStart{0};
  std::vector<int> m_frontierNodes;
  std::vector<float> m_frontierWeights;
  std::unique_ptr<ClusterTree> m_tree;        ///< with clustering
  std::vector<ClusterLink> m_clusterLinks;    ///< sorted by receiver node after each refinement
  std::vector<ClusterSample> m_clusterSamples;  ///< the cluster links' source polygons (ClusterLink::sampleFirst)
  std::vector<Rgb> m_nodeReflected, m_nodeEmitted;  ///< per node: Σ A (B − E), Σ A E (W)
  std::vector<std::array<double, 6>> m_nodeAxisPower;  ///< per node: Σ max_c(A B) (n_k)^± (ClusterNode::axisArea's order)
  std::vector<Rgb> m_clusterH, m_clusterHd;   ///< per polygon: irradiance over cluster links (reflected, emitted)
  SolverStats m_stats;
  SolutionInvariants m_invariants;
  mutable std::vector<Rgb> m_vertexRadiosity;  ///< vertexRadiosity() of the finished run (checkInvariants)
  mutable bool m_vertexRadiosityValid = false;
  MemoryBudget m_budget{0};
  std::string m_progressLabel;  ///< "iteration k: ", the prefix of the progress bars of the phases  ///< the run's memory limit (SolverOptions::memoryLimitBytes)
};

}  // namespace penumbra
