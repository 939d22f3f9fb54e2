#pragma once
/// The 2D point of the tree, and the dominant-axis frame that takes a plane's points to it (the receivers
/// of the discontinuity mesh, the quadtree's point location, ear clipping, the receiver drawings, the
/// oracle's light plane).
#include <array>

#include "geometry/vec3.h"

namespace penumbra {

/// A point (or vector) in 2D: ([0], [1]).
using Vec2 = std::array<double, 2>;

/// Twice the signed area of triangle (a, b, c), positive when it turns counter-clockwise (rounded, not
/// exact: geometry/predicates.h has the exact predicates).
inline double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/// The 2D frame of a plane with normal n that drops n's dominant coordinate (dominantAxis): a point p maps
/// to (p[u], sign × p[v]) with u = drop + 1, v = drop + 2 (mod 3). Coordinates are copied (and negated),
/// never rounded.
/// - oriented(n): sign = −1 when n[drop] < 0, so that counter-clockwise in 2D is counter-clockwise about n
///   (the polygon seen from its front).
/// - unoriented(n): sign = +1; a mirror image for half the normals (areas and incidence unchanged,
///   orientation not).
struct AxisFrame {
  int drop = 2, u = 0, v = 1;
  double sign = 1;

  static AxisFrame unoriented(const Vec3& n) {
    AxisFrame f;
    f.drop = dominantAxis(n);
    f.u = (f.drop + 1) % 3;
    f.v = (f.drop + 2) % 3;
    return f;
  }
  static AxisFrame oriented(const Vec3& n) {
    AxisFrame f = unoriented(n);
    f.sign = n[f.drop] >= 0 ? 1.0 : -1.0;
    return f;
  }
  /// True when 2D counter-clockwise is clockwise about the normal the frame was built from.
  bool mirrored(const Vec3& n) const { return sign * n[drop] < 0; }

  Vec2 operator()(const Vec3& p) const { return {p[u], sign * p[v]}; }

  /// The point of the plane n·p = offset whose frame coordinates are q (precondition: n[drop] ≠ 0, true
  /// for the normal the frame was built from).
  Vec3 lift(const Vec2& q, const Vec3& n, double offset) const {
    Vec3 p;
    p[u] = q[0];
    p[v] = sign * q[1];
    p[drop] = (offset - n[u] * p[u] - n[v] * p[v]) / n[drop];
    return p;
  }
};

}  // namespace penumbra
