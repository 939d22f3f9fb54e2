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
#include <array>
#include <cstdint>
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

struct Element {
  int polygon = -1;      ///< input polygon this element belongs to
  int parent = -1;       ///< -1 for roots
  int firstChild = -1;   ///< children are the contiguous range [firstChild, firstChild + childCount)
  int childCount = 0;
  int depth = 0;
  ElementShape shape = ElementShape::Quad;
  uint8_t cornerCount = 0;
  std::array<int, 4> corners{-1, -1, -1, -1};  ///< vertex indices, counter-clockwise about the normal
  double area = 0;
  Vec3 centroid;

  bool isLeaf() const { return childCount == 0; }
};

class Mesh {
 public:
  /// One root per scene polygon: quads and triangles as they are, larger convex polygons as a Polygon
  /// element whose first subdivision is a fan of triangles around the centroid. `minArea` is A_ε (see
  /// canSubdivide). The scene must outlive the mesh.
  static Mesh fromScene(const Scene& scene, double minArea);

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

  /// Corner positions of e (cornerCount of them). Clusters have none.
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

  /// Leaf neighbours: for every element id, the leaves of the same polygon sharing a piece of one of its
  /// edges (empty for inner nodes). Implicit quadtree/triangle neighbours, found through the shared
  /// midpoint vertices: an edge is matched with its reverse, descending into split halves (finer
  /// neighbours) and climbing to the edge it is half of (a coarser neighbour). Symmetric. O(leaves).
  std::vector<std::vector<int>> leafNeighbours() const;

  /// Leaves, in element order.
  std::vector<int> leaves() const;
  int leafCount() const;

  /// Checks the invariants: children areas sum to the parent's, depths, parents; aborts on violation.
  void validate() const;

 private:
  int addVertex(const Vec3& p);
  int midpoint(int a, int b);
  int addElement(Element e);
  void finishElement(Element& e) const;

  const Scene* m_scene = nullptr;
  double m_minArea = 0;
  std::vector<Element> m_elements;
  std::vector<Vec3> m_vertices;
  std::vector<int> m_roots;
  std::unordered_map<uint64_t, int> m_midpoints;  ///< (min vertex, max vertex) → midpoint vertex
};

}  // namespace penumbra
