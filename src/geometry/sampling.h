#pragma once
/// Sampling points on convex polygons for Monte Carlo estimates over an area (shadow rays to lights).
/// Bilinear patches for quads, area-CDF fans otherwise: the one sampler of the shadow rays to the lights
/// (render/direct.cpp's direct light, visibility/ray_visibility.cpp).
#include <span>
#include <vector>

#include "geometry/vec3.h"

namespace penumbra {

/// A point on a polygon and its weight: the area density of the map from the unit square at that point
/// (|Jacobian|), so that mean(f(point) × weight) over uniform (u1, u2) estimates ∫ f dA.
struct PolygonSample {
  Vec3 point;
  double weight = 0;
};

/// Maps the unit square onto a convex polygon.
/// - Quads: the bilinear patch through the four corners, which for a convex quad maps the unit square
///   one-to-one onto it; square strata stay compact on the polygon. The weight is the exact Jacobian,
///   so estimates are unbiased for any convex quad (not uniform in area unless a parallelogram).
/// - Other convex polygons: u1 picks a fan triangle (v0, v[k], v[k+1]) by the area CDF and is rescaled to
///   [0, 1] within it, then (u1', u2) → the square-root barycentric map (Shirley 1992): uniform in area,
///   weight = area everywhere.
/// Keeps a copy of the vertices. Precondition: a convex polygon with at least 3 vertices.
class PolygonSampler {
 public:
  explicit PolygonSampler(std::span<const Vec3> vertices);

  /// The point for (u1, u2) ∈ [0, 1)². O(1) for quads, O(vertices) otherwise.
  PolygonSample sample(double u1, double u2) const;

  /// Σ of the fan triangle areas (the polygon's area for a planar convex polygon).
  double area() const { return m_area; }

 private:
  std::vector<Vec3> m_v;
  std::vector<double> m_fanArea;  ///< area of fan triangle (v0, v[k+1], v[k+2]) at index k
  double m_area = 0;
};

}  // namespace penumbra
