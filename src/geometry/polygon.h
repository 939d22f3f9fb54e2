#pragma once
/// Planar polygons in 3D: area, normal, plane fit, convexity, triangulation.
#include <array>
#include <optional>
#include <vector>

#include "geometry/vec2.h"
#include "geometry/vec3.h"

namespace penumbra {

/// Newell's vector: 2 × area × unit normal for a planar polygon, robust for non-convex loops.
Vec3 newellNormal(const std::vector<Vec3>& v);

/// Area of a planar polygon (half the length of Newell's vector).
double polygonArea(const std::vector<Vec3>& v);

/// Area-weighted centroid of a planar polygon.
Vec3 polygonCentroid(const std::vector<Vec3>& v);

/// Largest distance between two vertices. O(n²).
double polygonDiameter(const std::vector<Vec3>& v);

/// Largest distance of a vertex from the plane through the centroid with Newell's normal.
double planarityDeviation(const std::vector<Vec3>& v);

/// True when the polygon, projected along its normal, is strictly convex (collinear vertices allowed).
bool isConvex(const std::vector<Vec3>& v);

/// Ear-clipping triangulation of a simple (or weakly simple: a hole joined by a bridge whose ends are
/// repeated positions) planar polygon (any orientation). Returns index triples into v,
/// with the input orientation, or nullopt if the loop is not simple enough to clip. O(n³) worst case;
/// input faces are small.
std::optional<std::vector<std::array<int, 3>>> triangulatePolygon(const std::vector<Vec3>& v);

/// True when q is within `tolerance` of the closed 2D loop's boundary (the distance to its nearest edge).
bool nearLoopBoundary(const std::vector<Vec2>& loop, const Vec2& q, double tolerance);

}  // namespace penumbra
