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
Image meshImage(const Scene& scene, const RayCaster& caster, const Mesh& mesh, const CameraDesc& camera,
                const Image& shaded, double exposure);

}  // namespace penumbra
