#pragma once
/// The seam between the radiosity solver and the visibility of the light sources: how a link's form
/// factor and class are estimated. Ray casting between the two elements (RayLinks: QT/RT, DM/RT) and the
/// exact point visibility of the light, the oracle or the backprojections (SourceVisibilityLinks: QT/exact,
/// QT/BP, DM/BP), implement it. The solver asks its estimator for every link and for what it can do
/// (keep sources whole, exact visibility at points), never which one it holds. study::ConfiguredRun is
/// the factory that picks one. Both are implemented in solver.cpp, beside the solver.
#include <cstdint>
#include <functional>
#include <vector>

#include "hierarchy/mesh.h"
#include "radiosity/link.h"
#include "raycast/ray_caster.h"
#include "visibility/source_visibility.h"

namespace penumbra {

struct SolverOptions;

/// What estimates cost, added to the solver's statistics.
struct LinkCost {
  long rays = 0;               ///< shadow rays cast
  long sourceEvaluations = 0;  ///< SourceVisibility::evaluate calls
};

class LinkEstimator {
 public:
  virtual ~LinkEstimator() = default;
  /// The estimate of link receiver ← source (element ids of the mesh the estimator was built on; the
  /// mesh may have grown since), deterministic in the pair and the seed. Adds its cost to `cost`.
  /// Thread-safe.
  virtual Link estimate(int receiver, int source, LinkCost& cost) const = 0;
  /// estimate(), except that the estimator may return a cheaper first estimate, marked
  /// Link::provisional, when that one already satisfies `surelySplit` (the solver's refinement test with
  /// a margin): refinement then splits the link and never gathers over it, so only the decision needs
  /// it. The default computes the full estimate.
  virtual Link estimateOrSplit(int receiver, int source, const std::function<bool(const Link&)>& surelySplit,
                               LinkCost& cost) const {
    (void)surelySplit;
    return estimate(receiver, source, cost);
  }
  /// True when refinement must not subdivide light sources (the paper keeps the source whole with exact
  /// visibility: links from it are refined on the receiver side only).
  virtual bool keepsSourcesWhole() const = 0;
  /// The exact visibility of the light sources from a point, for the exact direct irradiance at vertices
  /// (SolverOptions::directAtVertices); nullptr when the estimator has none (ray casting).
  virtual const SourceVisibility* pointVisibility() const = 0;
  /// The ray caster the estimator casts its shadow rays with, which the solver's cluster links share
  /// (SolverOptions::clustering); nullptr when it has none.
  virtual const RayCaster* rayCaster() const { return nullptr; }
};

/// Every link by shadow rays between SolverOptions::rays jittered stratified pairs of points of its two
/// elements: the symmetric estimate A_p F_pq ≈ G_pq of docs/algorithms.md (exact point-to-element form
/// factors at both ends times the ray's visibility; SolverOptions::nearPoints more points for the
/// unoccluded part of near pairs and of links with a light within SolverOptions::lightGridReach; pairs
/// wholly in front of each other by a midpoint rule instead, SolverOptions::midpointRule). Light
/// sources may be split. estimateOrSplit returns the N-point estimate, before those more points, when it
/// already satisfies the test.
class RayLinks final : public LinkEstimator {
 public:
  /// `mesh` and `caster` must outlive the estimator. Reads rays, nearPoints, lightGridReach, seed,
  /// kernelVisibility and midpointRule of `options`.
  RayLinks(const Mesh& mesh, const RayCaster& caster, const SolverOptions& options);
  Link estimate(int receiver, int source, LinkCost& cost) const override;
  Link estimateOrSplit(int receiver, int source, const std::function<bool(const Link&)>& surelySplit,
                       LinkCost& cost) const override;
  bool keepsSourcesWhole() const override { return false; }
  const SourceVisibility* pointVisibility() const override { return nullptr; }
  const RayCaster* rayCaster() const override { return &m_caster; }

 private:
  bool isLightElement(int e) const { return m_isLight[m_mesh.element(e).polygon]; }
  /// True when every corner of b lies strictly in front of a's plane (a, b with corners).
  bool whollyInFront(const Element& a, const Element& b) const;
  /// Points per axis of the midpoint rule (SolverOptions::midpointRule) for a pair at centroid distance²
  /// r2 with areas A_p + A_q = `areas`, `near` and `grid` as the jittered estimate decides them.
  static int midpointSide(double r2, double areas, bool near, bool grid);
  /// The midpoint rule's G = ½-weighted Σ A F (as the jittered estimate's symmetric G) of lo, hi on a
  /// side × side grid per element; both wholly in front of each other (Lambert on the corners, no clip).
  double midpointG(int lo, int hi, double wLo, double wHi, int side) const;

  const Mesh& m_mesh;
  const RayCaster& m_caster;
  int m_rays;
  int m_nearPoints;
  double m_lightGridReach;
  uint64_t m_seed;
  bool m_kernelVisibility;         ///< partial links: visibility weighted by each ray's kernel
  bool m_midpointRule;             ///< SolverOptions::midpointRule (with kernelVisibility)
  std::vector<uint8_t> m_isLight;  ///< per polygon
};

/// Links from light sources by exact point visibility: F_pq is the mean of the point-to-visible-source
/// form factors at SolverOptions::sourceQuadrature stratified points of the receiver (each term exact,
/// only the quadrature over p approximate); the class is proven on the shaft between the receiver's
/// outline and the source when `sources` is exact, else judged at the points and the corners. Every other
/// link by RayLinks. Light sources are kept whole.
class SourceVisibilityLinks final : public LinkEstimator {
 public:
  /// `mesh`, `caster` and `sources` must outlive the estimator. Reads rays, nearPoints, seed,
  /// sourceQuadrature, and srcEps, sourceRefinement and irradianceGrid (the irradiance criterion) of `options`.
  SourceVisibilityLinks(const Mesh& mesh, const RayCaster& caster, const SourceVisibility& sources,
                        const SolverOptions& options);
  Link estimate(int receiver, int source, LinkCost& cost) const override;
  /// Links between reflectors as RayLinks::estimateOrSplit; links from a source in full.
  Link estimateOrSplit(int receiver, int source, const std::function<bool(const Link&)>& surelySplit,
                       LinkCost& cost) const override;
  bool keepsSourcesWhole() const override { return true; }
  const SourceVisibility* pointVisibility() const override { return &m_sources; }
  const RayCaster* rayCaster() const override { return m_rays.rayCaster(); }

 private:
  Link estimateSourceLink(int receiver, int source, long* evaluations) const;
  /// Link::interpolationError of receiver ← source (SolverOptions::SourceRefinement::kIrradiance): -1 for
  /// elements without corners. Costs corners + irradianceGrid² evaluations.
  double interpolationError(int receiver, int source, long* evaluations) const;

  RayLinks m_rays;  ///< links between reflectors
  const Mesh& m_mesh;
  const SourceVisibility& m_sources;
  int m_quadrature;
  int m_irradianceGrid;  ///< interior points per axis of the irradiance criterion, 0 when it is off
  uint64_t m_seed;
  std::vector<uint8_t> m_isLight;  ///< per polygon
};

}  // namespace penumbra
