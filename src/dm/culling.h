#pragma once
/// Spatial culling for the event generation (issue 15, item 2): a bounding-volume hierarchy over boxes
/// (of occluders, receivers, edges or vertices), asked which boxes a plane, a line, a box or the
/// dihedral wedge of planes through a line that meet the light may touch. Every query is conservative
/// (a superset of the items it names: the caller keeps its own exact test on each) and returns item
/// indices in ascending order, so that a loop over the candidates visits them in the order the loop
/// over all items did and takes the same decisions: the output does not change, only the items the
/// exact tests would have rejected at their first step are skipped.
#include <vector>

#include "geometry/plane.h"
#include "geometry/vec3.h"

namespace penumbra::dm {

class BoxTree {
 public:
  BoxTree() = default;
  /// Builds over `boxes` (item i has boxes[i]; empty boxes are never returned). O(n log n).
  explicit BoxTree(const std::vector<Bounds3>& boxes);
  /// A tree that culls nothing: every query returns every item 0 … n − 1 (the all-pairs loops, to test
  /// the culling against).
  static BoxTree everything(size_t n);

  size_t size() const { return m_count; }

  /// Items whose box holds points x with |plane.value(x)| ≤ pad (every box meeting the slab).
  void nearPlane(const Plane& plane, double pad, std::vector<int>& out) const;
  /// Items whose box, grown by pad on every side, meets the line o + t·w for some t in [tmin, tmax]
  /// (±INFINITY for a ray or a whole line). w need not be unit; t is in its units.
  void alongLine(const Vec3& o, const Vec3& w, double tmin, double tmax, double pad, std::vector<int>& out) const;
  /// Items whose box, grown by pad, overlaps `box`.
  void overlapping(const Bounds3& box, double pad, std::vector<int>& out) const;
  /// Items whose box may hold a point x such that the plane through x and the line (a, a + d) comes
  /// within `tolerance` of the convex polygon `light` (its vertices not all more than `tolerance` on
  /// one side: dm::cutPolygon's test): the boxes not wholly on one side of every plane through the line
  /// and a light vertex. The side of light vertex L of the plane through the line and x is
  /// det(d, x − a, L − a) / |d × (x − a)|, and |d × (x − a)| ≤ |d| r for r the farthest distance from a
  /// of the box, so a box is dropped when every det exceeds |d| (tolerance r + slack) with one sign;
  /// `slack` (a length², e.g. margin × diagonal) covers the rounding of the caller's plane, which is
  /// ill-conditioned for x near the line.
  void inLineWedge(const Vec3& a, const Vec3& d, const std::vector<Vec3>& light, double tolerance, double slack,
                   std::vector<int>& out) const;

 private:
  struct Node {
    Bounds3 box;
    int first = 0, count = 0;  ///< leaf: items m_items[first, first + count); inner: count = 0
    int left = -1, right = -1;
  };
  int build(std::vector<int>& items, int first, int count, const std::vector<Bounds3>& boxes);
  template <class Accept>
  void collect(const Accept& accept, std::vector<int>& out) const;

  std::vector<Node> m_nodes;
  std::vector<int> m_items;
  std::vector<Bounds3> m_boxes;
  size_t m_count = 0;
  bool m_everything = false;
};

Bounds3 polygonBox(const std::vector<Vec3>& v);
/// The box of the points q of the plane of convex polygon v (counter-clockwise about plane.n, unit)
/// whose signed in-plane distance to every edge line of positive length is ≥ −margin (EeeSurface::at's
/// insideMargin, frontSides' tests with a tolerance): the polygon with each edge line moved out by
/// margin, whose vertex between edges with outward unit normals m1, m2 moves by
/// margin (m1 + m2) / (1 + m1·m2); grown by the vertices' distance to the plane and by margin again.
/// An edge turning back on the one before (1 + m1·m2 below tol::kDmCullSpike) or fewer than three edges
/// give a box holding everything.
Bounds3 grownPolygonBox(const std::vector<Vec3>& v, const Plane& plane, double margin);

}  // namespace penumbra::dm
