#pragma once
/// Export of a solved solution as a mesh carrying radiosity.
#include <string>

#include "radiosity/solver.h"

namespace penumbra {

/// The leaf polygons in scene units as binary little-endian PLY: vertex x y z, float radiosity_r/g/b
/// (interpolated vertex radiosity, W/m²) and uchar red green blue (display colours, tone-mapped like the images:
/// radiance B/π, 2^exposure, sRGB); face vertex_indices with float radiosity_r/g/b (the leaf's own value). Vertices are
/// those of the mesh that leaves use, per polygon, so each polygon's shading is continuous, then the other
/// polygons' vertices lying on a leaf's edge, added to that leaf (LeafMesh): no face has a vertex of another
/// inside one of its edges (no T-junction). solution.glb has the same vertices in the same order.
void writeSolutionPly(const std::string& path, const Solver& solver, double exposure);

}  // namespace penumbra
