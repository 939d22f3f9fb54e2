#pragma once
/// Sutherland–Hodgman against one half-space: the one polygon clipper of the tree, in 2D and 3D (the light
/// clipped to a receiver's tangent half-space, contact footprints cut by a receiver's edges, the mixed
/// hierarchy's covered areas). The oracle's exact clipper (visibility/exact_visibility.cpp) is the same
/// algorithm on exact numbers and stays there.
#include <span>
#include <vector>

#include "geometry/vec2.h"
#include "geometry/vec3.h"

namespace penumbra {

namespace clip_detail {
inline Vec3 along(const Vec3& a, const Vec3& b, double t) { return a + (b - a) * t; }
inline Vec2 along(const Vec2& a, const Vec2& b, double t) { return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])}; }
}  // namespace clip_detail

/// The part of loop `loop` where value(p) ≥ −eps (a convex polygon stays one convex polygon; any other loop
/// keeps the winding number of every point off the boundary, with edges along the cut where it folds). Each vertex with value ≥ −eps is kept; each edge
/// (a, b) whose ends lie strictly on opposite sides (one value > eps, the other < −eps) adds its crossing
/// point a + (b − a) t, t = value(a) / (value(a) − value(b)), computed from the edge's first end so
/// that the two sides of a cut share it. Output order: each kept vertex followed by the crossing on its
/// outgoing edge, starting at loop[0]; orientation kept. Nothing is dropped for being short: the result
/// may have fewer than 3 points. `value` is any signed function that is affine along edges (a plane
/// value, a 2D cross product). O(loop size).
template <class P, class Value>
std::vector<P> clipLoopToHalfSpace(std::span<const P> loop, const Value& value, double eps = 0) {
  std::vector<P> out;
  const size_t n = loop.size();
  if (n == 0) return out;
  out.reserve(n + 2);
  double da = value(loop[0]);
  for (size_t i = 0; i < n; ++i) {
    const P& a = loop[i];
    const P& b = loop[(i + 1) % n];
    const double db = value(b);
    if (da >= -eps) out.push_back(a);
    if ((da > eps && db < -eps) || (da < -eps && db > eps)) out.push_back(clip_detail::along(a, b, da / (da - db)));
    da = db;
  }
  return out;
}
template <class P, class Value>
std::vector<P> clipLoopToHalfSpace(const std::vector<P>& loop, const Value& value, double eps = 0) {
  return clipLoopToHalfSpace(std::span<const P>(loop), value, eps);
}

}  // namespace penumbra
