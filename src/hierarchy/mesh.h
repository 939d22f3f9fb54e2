#pragma once
/// The element hierarchy ("mesh") the radiosity solver works on: one tree per input polygon, elements as
/// index handles over flat arrays (geometry-central style), vertices shared between the leaves of a
/// polygon so that radiosity can be interpolated.
///
/// Two builders fill it: the regular quadtree (here: `Mesh::fromScene`, every root its input polygon,
/// refined on demand by `subdivide`) and, later, the discontinuity-mesh builder, which attaches irregular
/// triangles and clusters under quadtree nodes *before* the solver runs. The solver only calls
/// `canSubdivide` / `subdivide` / `children`: an element that already has children (pre-built by a
/// builder) is "subdivided" by descending to them; one without is split regularly (quads into 4 by
/// their midpoints, triangles into 4 by their edge midpoints). Area weights are always A_child / A_parent.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <unordered_map>
#include <vector>

#include "geometry/vec3.h"
#include "scene/scene.h"

namespace penumbra {

enum class ElementShape : uint8_t {
  Quad,      ///< convex quadrilateral; children by edge midpoints and the bilinear centre
  Triangle,  ///< triangle; children by edge midpoints
  Polygon,   ///< convex input polygon with more than 4 vertices: split into a fan of triangles
  Cluster,   ///< a group of pre-built children with no shape of its own (discontinuity-mesh clusters)
};

/// Where an element comes from (pictures, statistics, tests): the regular quadtree or triangle split, or the
/// discontinuity-mesh hierarchy builder (hierarchy/dm_hierarchy.h).
enum class ElementOrigin : uint8_t {
  Regular,  ///< a root, or made by a regular split (quadtree, triangle into 4, polygon fan)
  DmFace,   ///< an initial triangle lying in a penumbra or umbra face of the discontinuity mesh
  Fill,     ///< an initial triangle of the lit region between quadtree leaves and the shadow boundary
  Cluster,  ///< an internal node grouping initial triangles (bottom-up clustering)
};

struct Element {
  int polygon = -1;      ///< input polygon this element belongs to
  int parent = -1;       ///< -1 for roots
  int firstChild = -1;   ///< children are the contiguous range [firstChild, firstChild + childCount)
  int childCount = 0;
  int depth = 0;
  ElementShape shape = ElementShape::Quad;
  ElementOrigin origin = ElementOrigin::Regular;
  uint8_t cornerCount = 0;
  std::array<int, 4> corners{-1, -1, -1, -1};  ///< vertex indices, counter-clockwise about the normal
  double area = 0;
  Vec3 centroid;

  bool isLeaf() const { return childCount == 0; }
};

/// The boundary of every leaf as drawn and interpolated: its corners, counter-clockwise, with the
/// T-vertices (corners of neighbouring leaves lying inside one of its edges) inserted in order. CSR
/// storage indexed by element id (inner nodes have an empty range).
struct LeafBoundaries {
  std::vector<int> offsets;   ///< size elementCount + 1
  std::vector<int> vertices;  ///< mesh vertex ids
  std::span<const int> of(int e) const {
    return {vertices.data() + offsets[e], static_cast<size_t>(offsets[e + 1] - offsets[e])};
  }
};

/// Two leaf edges of one polygon that share a piece of positive length (opposite directions).
struct EdgeMatch {
  int leafA = -1, edgeA = -1;  ///< edge k of a leaf runs from corner k to corner k+1
  int leafB = -1, edgeB = -1;
};

class Mesh {
 public:
  /// One root per scene polygon: quads and triangles as they are, larger convex polygons as a Polygon
  /// element whose first subdivision is a fan of triangles around the centroid (made at once unless
  /// `fanPolygons` is false: builders that pre-build hierarchies then call subdivide themselves).
  /// `minArea` is A_ε (see canSubdivide). The scene must outlive the mesh.
  static Mesh fromScene(const Scene& scene, double minArea, bool fanPolygons = true);

  const Scene& scene() const { return *m_scene; }
  int elementCount() const { return static_cast<int>(m_elements.size()); }
  const Element& element(int e) const { return m_elements[e]; }
  std::span<const Element> elements() const { return m_elements; }
  int root(int polygon) const { return m_roots[polygon]; }
  int rootCount() const { return static_cast<int>(m_roots.size()); }
  const Vec3& vertex(int v) const { return m_vertices[v]; }
  int vertexCount() const { return static_cast<int>(m_vertices.size()); }
  double minArea() const { return m_minArea; }

  /// Children of e (empty for a leaf).
  std::span<const Element> childElements(int e) const;
  /// Ids of e's children.
  std::vector<int> children(int e) const;

  /// True when the solver may refine e: it has pre-built children, or its area is at least 4·A_ε, so
  /// that regular children are no smaller than A_ε.
  bool canSubdivide(int e) const;

  /// Makes sure e has children (splitting it regularly if it has none) and returns their id range start.
  /// Not thread-safe: the solver creates elements from one thread in a deterministic order.
  int subdivide(int e);

  // --- For hierarchy builders (before the solver runs) ---
  /// The children a regular split of `parent` would make (vertices and midpoints created and shared as
  /// subdivide does), not added to the mesh; their parent and depth are left for attachChildren.
  std::vector<Element> regularChildren(const Element& parent);
  /// Makes `kids` the children of leaf e (one contiguous range), setting their parent, depth and polygon;
  /// returns the first child id. Each kid's area must already be set (finish() for elements with corners).
  int attachChildren(int e, std::vector<Element> kids);
  /// A new vertex (not shared with anything yet).
  int addVertex(const Vec3& p);
  /// For builders: the outline of a cluster (vertex ids of a convex polygon containing it, in order),
  /// which cornerPositions then returns (exact link classification by shafts needs a convex outline).
  void setOutline(int e, std::vector<int> vertices) { m_outlines[e] = std::move(vertices); }
  /// For builders: marks vertex v as a vertex of the initial discontinuity-mesh triangles.
  void markDmVertex(int v) {
    if (static_cast<int>(m_dmVertex.size()) <= v) m_dmVertex.resize(v + 1, 0);
    m_dmVertex[v] = 1;
  }
  /// True for the vertices of the initial discontinuity-mesh triangles (see markDmVertex).
  bool isDmVertex(int v) const { return v < static_cast<int>(m_dmVertex.size()) && m_dmVertex[v]; }
  /// For builders: the hidden contact footprints on polygon `polygon` (convex outlines in its plane,
  /// counter-clockwise about its normal; hierarchy/contact.h) whose outlines are element boundaries, and
  /// the discontinuity-mesh edges the outlines replaced (segments in the plane, as the DM traced them,
  /// before snapping; pairs of points), within `offset` of them: see directProbe.
  void setFootprints(int polygon, std::vector<std::vector<Vec3>> outlines, std::vector<Vec3> replaced, double offset);
  /// Where the exact direct irradiance of vertex v (of a leaf of `polygon`) is evaluated for the
  /// displayed radiosity: the vertex itself, except on a footprint's outline (setFootprints) when a
  /// discontinuity-mesh edge the outline replaced passes within `offset` outside the footprint: then the
  /// nearest point of that edge. On the outline itself the irradiance is a degenerate limit (at the foot
  /// of an occluder's lit face it dips within a fraction of a millimetre, where the face hides the light
  /// behind its plane: 7 % at desk_chair's keyboard, and at a corner it can be 0); the discontinuity
  /// mesh bounds that sliver by its own edge, which the snapping merged into the outline, and without
  /// footprints the hierarchy's vertex would lie on that edge (docs/results.md, issue 14 session 13).
  Vec3 directProbe(int v, int polygon) const;
  /// For builders: marks element e (one with pre-built children) as straddling a hidden contact
  /// footprint's outline, part of it hidden and part not (hierarchy/contact.h): the solver keeps no link
  /// that gathers on it (its mean would average the hidden part in; its children, which do not straddle,
  /// take them), and with `asSource` none that shoots from it either.
  void markStraddling(int e, bool asSource) {
    if (static_cast<int>(m_straddling.size()) <= e) m_straddling.resize(e + 1, 0);
    m_straddling[e] = asSource ? 3 : 1;
  }
  /// True for the elements marked by markStraddling.
  bool straddlesFootprint(int e) const { return e < static_cast<int>(m_straddling.size()) && m_straddling[e]; }
  /// True for the elements marked by markStraddling with `asSource`.
  bool straddlesAsSource(int e) const { return e < static_cast<int>(m_straddling.size()) && (m_straddling[e] & 2); }
  /// For builders: the share of element e's area inside a hidden footprint (in [0, 1]), for a straddling
  /// element whose links as a source are split only where that share matters (FootprintLinks::kPower).
  void setHiddenShare(int e, double share) {
    if (static_cast<int>(m_hiddenShare.size()) <= e) m_hiddenShare.resize(e + 1, -1.0f);
    m_hiddenShare[e] = static_cast<float>(std::clamp(share, 0.0, 1.0));
  }
  /// The share set by setHiddenShare, or −1 when none was set (a straddling source then has every link
  /// split on its side).
  double hiddenShare(int e) const { return e < static_cast<int>(m_hiddenShare.size()) ? m_hiddenShare[e] : -1.0; }
  /// Area and centroid of an element from its corners.
  void finish(Element& e) const { finishElement(e); }

  /// Corner positions of e (cornerCount of them); a cluster's outline (setOutline), if it has one; an
  /// unsplit Polygon root's polygon.
  std::vector<Vec3> cornerPositions(int e) const;

  /// The point of e at parameters (u, v) in [0,1)²: bilinear for quads, the square-to-triangle map
  /// (sqrt warp, uniform in area) for triangles, area-proportional over the children for clusters and
  /// polygons. Used for stratified sample points.
  Vec3 samplePoint(int e, double u, double v) const;

  /// The leaf of polygon `polygon`'s tree that contains point p (p on the polygon's plane), descending
  /// by containment tests in the plane. Points on shared edges go to either side. O(depth).
  int locateLeaf(int polygon, const Vec3& p) const;

  /// Interpolation weights of p inside leaf e over its corners (barycentric for triangles, inverse
  /// bilinear for quads). Returns the number of corners; weights sum to 1.
  int cornerWeights(int e, const Vec3& p, std::array<double, 4>& w) const;

  /// F(dA_x → e): the exact unoccluded form factor from a differential area at x with unit normal n to
  /// element e (Lambert's formula on e clipped to x's tangent half-space; a cluster sums its children);
  /// 0 when x is not in front of e's (one-sided) polygon. O(corners) or O(descendants) for clusters.
  double pointFormFactor(const Vec3& x, const Vec3& n, int e) const;

  /// The vertex created at the midpoint of edge (a, b) by a split, or -1 if that edge was never split.
  int findMidpoint(int a, int b) const;

  /// Every pair of leaf edges of one polygon sharing a piece of positive length: collinear to 1e-10 of the
  /// polygon's extent, opposite directions, overlapping by more than that. Works on any mix of quads,
  /// triangles and pre-built discontinuity-mesh triangles (no implicit structure needed). Each pair once.
  /// O(edges × edges per grid cell).
  std::vector<EdgeMatch> matchLeafEdges() const;

  /// Leaf neighbours: for every element id, the leaves of the same polygon sharing a piece of one of its
  /// edges (empty for inner nodes), from matchLeafEdges. Symmetric.
  std::vector<std::vector<int>> leafNeighbours() const;

  /// The leaves' boundaries with T-vertices (see LeafBoundaries), computed once per mesh state
  /// (recomputed after subdivisions). Thread-safe.
  const LeafBoundaries& leafBoundaries() const;

  /// Interpolation weights of p inside leaf e over its boundary vertices (leafBoundaries().of(e)): the
  /// corner weights when it has no T-vertex, else mean value coordinates over the boundary polygon, which
  /// are linear along every piece of its edges, so that interpolation is continuous across T-vertices.
  /// Fills w (one weight per boundary vertex, summing to 1; empty when e has no corners) and returns the
  /// boundary vertices they weigh.
  std::span<const int> boundaryWeights(int e, const Vec3& p, std::vector<double>& w) const;

  /// Leaves, in element order.
  std::vector<int> leaves() const;
  int leafCount() const;

  /// Checks the invariants: children areas sum to the parent's, depths, parents; aborts on violation.
  void validate() const;

 private:
  int midpoint(int a, int b);
  int addElement(Element e);
  void finishElement(Element& e) const;

  const Scene* m_scene = nullptr;
  double m_minArea = 0;
  std::vector<Element> m_elements;
  std::vector<Vec3> m_vertices;
  std::vector<int> m_roots;
  std::unordered_map<uint64_t, int> m_midpoints;  ///< (min vertex, max vertex) → midpoint vertex
  std::unordered_map<int, std::vector<int>> m_outlines;  ///< cluster → convex outline (vertex ids)
  struct Footprints {
    std::vector<std::vector<Vec3>> outlines;
    std::vector<Vec3> replaced;  ///< segments (pairs of points)
    double offset = 0;
  };
  std::unordered_map<int, Footprints> m_footprints;  ///< polygon → its constrained contact footprints
  std::vector<uint8_t> m_dmVertex;                       ///< per vertex: of an initial DM triangle
  std::vector<uint8_t> m_straddling;                     ///< per element: straddles a footprint (markStraddling)
  std::vector<float> m_hiddenShare;                      ///< per element: its area's hidden share (setHiddenShare), −1 unset
  struct BoundaryCache {
    std::mutex mutex;                  ///< taken only to recompute
    std::atomic<int> elementCount{-1};  ///< the mesh state the boundaries are of (published last)
    LeafBoundaries boundaries;
    BoundaryCache() = default;
    BoundaryCache(const BoundaryCache&) {}
    BoundaryCache& operator=(const BoundaryCache&) {
      elementCount = -1;
      return *this;
    }
  };
  mutable BoundaryCache m_boundaryCache;
};

}  // namespace penumbra
