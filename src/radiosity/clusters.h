#pragma once
/// Volume clusters above the input polygons (issue 15, item 1; after Smits, Arvo & Greenberg 1994 and
/// Sillion 1995): a binary tree of the polygons' bounding boxes built by median splits, whose leaves are
/// single polygons. The solver links pairs of nodes (cluster links) where the power a link can carry is
/// below ε_BF and pairs of polygons (element links, the ordinary hierarchy below) where it is not.
#include <array>
#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "geometry/vec3.h"
#include "hierarchy/mesh.h"
#include "raycast/ray_caster.h"

namespace penumbra {

struct ClusterNode {
  Vec3 lo, hi;          ///< bounding box of the polygons' vertices
  Vec3 centre;          ///< of the box (bounding sphere)
  double radius = 0;    ///< half the box's diagonal: every polygon lies in the sphere (centre, radius)
  double area = 0;      ///< Σ of the polygons' areas (m²)
  int first = 0;        ///< the polygons are ClusterTree::polygons()[first, first + count)
  int count = 0;
  int left = -1, right = -1;  ///< children (-1, -1 for a leaf: exactly one polygon)
  int parent = -1;            ///< -1 for the root; nodes are stored parents first
  /// Cone of the polygons' (one-sided) normals: every normal is within coneAngle (radians) of coneAxis;
  /// coneAngle ≥ π: any direction. A polygon's cone is its normal with angle 0.
  Vec3 coneAxis;
  double coneAngle = 0;
  /// Σ A_i (n_i,k)⁺ and Σ A_i (n_i,k)⁻ over the polygons, k = x, y, z (order +x −x +y −y +z −z): the
  /// projected area towards a direction ω is Σ_i A_i cos⁺(n_i·ω) ≤ Σ_k axisArea[k±] (±ω_k)⁺.
  std::array<double, 6> axisArea{};
  bool isLeaf() const { return left < 0; }
};

/// One source polygon of a cluster link's transfer: the link's receiver gathers Σ weight × (B − E) of its
/// samples' polygons (the reflected light by the polygons' own radiosities, not the node's mean).
struct ClusterSample {
  int polygon = -1;
  float weight = 0;  ///< A_b × Σ (over the link's point pairs on this polygon) cos⁺ cos⁺ V / (π r²) / N (dimensionless)
};

/// A link between two nodes: the receiver node gathers transfer × Φ_source (W/m² on each of its polygons),
/// Φ_source = Σ A_j B_j over the source node's polygons.
struct ClusterLink {
  int receiver = -1, source = -1;  ///< node ids
  double transfer = 0;             ///< mean kernel E[cos⁺θ_x cos⁺θ_y V / (π r²)] over the two nodes' areas (m⁻²)
  /// The same with the source's points drawn ∝ emitted power (0 when the source node has no emitter):
  /// what its emission is gathered with, Φ_emitted · transferEmitted. A node holding a light and the
  /// ceiling around it would otherwise spread the light's emission over the ceiling's area.
  double transferEmitted = 0;
  Vec3 direction;                  ///< unit vector from the receiver's centre to the source's
  /// The estimate test's own transfers (a seed of its own, independent of transfer/transferEmitted;
  /// NaN when the bound kept the link, untested): what every later refinement decides on. Deciding on
  /// the link's transfer itself would keep the links whose estimate came out low and reopen the others:
  /// biased low.
  float testTransfer = 0, testTransferEmitted = 0;
  /// Its source polygons: Solver's sample pool [sampleFirst, sampleFirst + sampleCount).
  uint32_t sampleFirst = 0, sampleCount = 0;
};

/// The axis components of a normal times a weight, in ClusterNode::axisArea's order: (n_k)⁺ w, (n_k)⁻ w.
std::array<double, 6> axisWeights(const Vec3& normal, double weight);

class ClusterTree {
 public:
  /// The tree over every polygon of `scene`. Median split of the polygons' centroids along the longest
  /// axis of their box, down to one polygon per leaf. O(N log N).
  explicit ClusterTree(const Scene& scene);

  int root() const { return 0; }
  const ClusterNode& node(int n) const { return m_nodes[n]; }
  int nodeCount() const { return static_cast<int>(m_nodes.size()); }
  /// The polygons in tree order (every node's a contiguous range).
  const std::vector<int>& polygons() const { return m_order; }
  /// The polygon of leaf n.
  int polygonOf(int n) const { return m_order[m_nodes[n].first]; }
  /// The leaf node of polygon p.
  int leafOf(int p) const { return m_leafOf[p]; }
  /// Upper bound of the fraction of a source node's power that can reach receiver node a from source
  /// node b: Ω/π, Ω the solid angle of a's bounding sphere from the nearest point of b's (a Lambertian
  /// emitter's intensity is at most B A / π, so the power onto anything within Ω is at most Φ Ω / π).
  /// 1 when the spheres are not separated.
  double transferBound(int a, int b) const;
  /// A tighter upper bound of the same fraction, with the polygons' orientations (issue 15, session 14):
  /// (cos_b / π) · min(Ω, cos_a A_a / g²), g the gap between the two bounding spheres, cos_b the largest
  /// cos⁺ between a normal of b's cone and a direction from b's sphere to a's, cos_a the same for a's
  /// normals and the directions back (for a narrow cone, nearly parallel polygons, also the extent of
  /// the other node's box along the axis over g, plus the cone's angle). Each factor bounds its part of the exact transfer
  /// ∫_a∫_b cos⁺θ_x cos⁺θ_y V/(π r²) / A_b: a Lambertian emitter's intensity is at most
  /// B A cos_b / π towards a, and a's polygons subtend at most Ω and at most Σ A_i cos_a / g² from any
  /// point of b. Never above transferBound; 1 when the spheres are not separated.
  double orientedTransferBound(int a, int b) const;
  /// The power (W) source node b can send onto receiver node a, at most: Φ_b × orientedTransferBound, and
  /// at most (1/π) I_b · min(Ω, P_a / g²) with I_b = Σ_k axisPower_b[k±] max (±ω_k)⁺ over the directions ω
  /// from b's sphere to a's (each polygon j of b has intensity Φ_j cos⁺(n_j·ω)/π ≤ Φ_j Σ_k (n_j,k)^± (ω_k)^±
  /// / π) and P_a the same sum of a's axisArea over the directions back: a mixed node (a desk's lit top
  /// facing up, its sides, its dark underside) is bounded by the polygons facing the receiver, not by
  /// its whole power. axisPower_b: Σ Φ_j (n_j,k)^± over b's polygons, Φ_j = max_c A_j B_j, in axisArea's order.
  double orientedPowerBound(int a, int b, double phiB, const std::array<double, 6>& axisPowerB) const;
  /// The transfer of link a ← b: the mean over `samples` stratified-by-area point pairs (x on a's
  /// polygons, y on b's) of cos⁺θ_x cos⁺θ_y V(x, y) / (π r²), V by shadow rays (counted in *rays). Then
  /// a gathers ∫_a∫_b B cos cos V/(π r²) / A_a ≈ transfer · Φ_b when b's radiosity is uniform.
  /// Clamped to transferBound(a, b) / A_a (the kernel is singular where the nodes come close).
  /// Deterministic in (a, b, seed). Thread-safe.
  /// emitted: y drawn ∝ emitted power (max_c Ke × area) over b's emitters instead (0 when b has none).
  /// sources (reflected transfer only): the visible point pairs' source polygons with their weights
  /// (ClusterSample, merged per polygon, in polygon order, scaled as the clamp scales the transfer), so
  /// that Σ weight B_polygon is the estimate without assuming b's radiosity uniform: with it, the light a
  /// node's bright polygons (a desk's lit top, facing the ceiling) send along the node's links was the
  /// node's mean (a closed office of one reflectance lost 0.65 % of its power).
  double transfer(const Mesh& mesh, const RayCaster& caster, int a, int b, int samples, uint64_t seed,
                  long* rays, bool emitted = false, std::vector<ClusterSample>* sources = nullptr) const;
  /// Σ max_c(Ke) × area over node n's polygons (W/m² × m²).
  double emittedWeight(int n) const { return m_emitPrefix[m_nodes[n].first + m_nodes[n].count] - m_emitPrefix[m_nodes[n].first]; }

 private:
  int build(const Scene& scene, std::vector<Vec3>& centroids, int first, int count);
  /// The normal cones, bottom-up (ClusterNode::coneAxis, coneAngle).
  void buildCones(const Scene& scene);
  /// The largest cos⁺ between a normal of node n's cone and a direction within angle spread of unit w;
  /// for a narrow cone (angle θ < 0.05) also at most θ + the extent of box [lo, hi] along the axis beyond
  /// n's own box, over gap.
  double maxCosine(int n, const Vec3& w, double spread, const Vec3& lo, const Vec3& hi, double gap) const;
  /// The geometry both oriented bounds share: the sphere bound, the gap between the bounding spheres, and
  /// (when they are separated) the direction w from b to a, the spread of the directions between the
  /// spheres about it, and the largest cosines of b's normals towards a and of a's back towards b.
  struct PairGeometry {
    double sphere = 1, gap = 0;
    bool separated = false;
    Vec3 w;
    double spread = 0, cosB = 0, cosA = 0;
  };
  PairGeometry pairGeometry(int a, int b) const;
  /// A polygon of node n chosen with probability ∝ area by u ∈ [0, 1).
  int pickPolygon(int n, double u) const;
  /// A polygon of node n chosen with probability ∝ emitted power by u ∈ [0, 1) (n must have an emitter).
  int pickEmitter(int n, double u) const;

  std::vector<ClusterNode> m_nodes;
  std::vector<int> m_order;
  std::vector<double> m_areaPrefix;  ///< Σ areas of m_order[0, i)
  std::vector<double> m_emitPrefix;  ///< Σ max_c(Ke) × area of m_order[0, i)
  std::vector<int> m_leafOf;         ///< per polygon
};

}  // namespace penumbra
