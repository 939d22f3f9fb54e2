#pragma once
/// Pictures of a radiosity solution: the shaded image (interpolated vertex radiosity) and the mesh image
/// (leaf outlines over the shaded image, hidden lines removed).
#include "radiosity/solver.h"
#include "render/image.h"
#include "render/renderer.h"

namespace penumbra {

/// Radiance B(x)/π of the solution at a visible point, B interpolated from `vertexValues` (see
/// Solver::vertexRadiosity) inside the leaf containing x; back faces are black. Keeps references to
/// its arguments.
RadianceFunction solutionRadiance(const Solver& solver, const std::vector<Rgb>& vertexValues);

/// The image with the outlines of the leaves drawn over it in red (red after tone mapping with
/// `exposure`): a pixel is an outline when the leaf seen at its centre differs from that of its right or
/// lower neighbour, so outlines appear only where visible.
/// With `elementLimit` > 0, the outlines of the hierarchy as it was when it had that many elements (each
/// leaf climbs to its ancestor below the limit): e.g. the initial mixed hierarchy after the solver refined it.
Image meshImage(const Scene& scene, const RayCaster& caster, const Mesh& mesh, const CameraDesc& camera,
                const Image& shaded, double exposure, int elementLimit = 0);

/// SVG drawing of the leaves of polygon `polygon` in its plane (dominant-axis projection), filled by
/// origin: regular quadtree cells blue, discontinuity-mesh (penumbra/umbra) triangles orange, fill
/// triangles of the lit shadow region green, with clusters' outlines dashed. Written atomically
/// (core/atomic_file.h); throws OutputError when the file cannot be written.
void writeHierarchySvg(const std::string& path, const Mesh& mesh, int polygon, double widthPx = 800);

}  // namespace penumbra
