#pragma once
/// The leaf mesh as the exports write it (solution.ply, solution.glb): without T-junctions, so without
/// cracks when rasterised.
#include <vector>

#include "core/rgb.h"
#include "geometry/vec3.h"
#include "radiosity/solver.h"

namespace penumbra {

/// Vertices and one boundary per leaf. A leaf's boundary holds its corners, its T-vertices (corners of
/// neighbouring leaves of its polygon inside its edges: LeafBoundaries) and the vertices of other polygons
/// that lie inside its edges (a wall's corners on the floor's border, the pieces of a split ceiling meeting
/// along a line), each added as a vertex of the leaf's own polygon with the value interpolated along the
/// edge. Neighbouring leaves, of one polygon or of two, then meet vertex to vertex.
struct LeafMesh {
  std::vector<Vec3> positions;
  std::vector<Rgb> values;      ///< the interpolated vertex radiosity (W/m²; Solver::vertexRadiosity)
  std::vector<int> polygonOf;   ///< the scene polygon whose vertex it is
  size_t meshVertices = 0;      ///< the first ones are the mesh's vertices (in order of first use), then the added
  std::vector<int> leaves;      ///< per boundary, its leaf (element id)
  std::vector<std::vector<int>> rings;  ///< per leaf with area: vertex ids around it, counter-clockwise
};

LeafMesh buildLeafMesh(const Solver& solver);

}  // namespace penumbra
