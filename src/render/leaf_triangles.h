#pragma once
/// Triangles of a leaf's boundary for the mesh exports (solution.glb, long PLY faces).
#include <array>
#include <vector>

#include "geometry/vec3.h"

namespace penumbra {

/// Triangles covering the convex polygon `ring` (a leaf's corners with its T-vertices in order, counter-
/// clockwise: LeafBoundaries) such that every point of the ring is a vertex of some triangle and no
/// point of the ring lies inside a triangle's edge. Neighbouring leaves then meet vertex to vertex, with
/// no T-junction, so that a rasteriser leaves no crack between them (a fan from one corner puts the
/// T-vertices of the corner's own edges inside the fan's edges). Ear clipping: a corner is cut off when
/// its triangle passes the loader's zero-area test (area > 4 × kDegenerateArea × diameter², as for the
/// fans before, so that reading the file back drops nothing) and what remains still has area. Returns
/// index triples into `ring`, counter-clockwise as the ring.
std::vector<std::array<int, 3>> triangulateLeafRing(const std::vector<Vec3>& ring);

}  // namespace penumbra
