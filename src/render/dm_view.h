#pragma once
/// The discontinuity mesh drawn over a camera image (the paper's Fig. 1(a)): DM edges projected through
/// the camera, hidden parts removed by ray casting, coloured by event type, drawn with Cairo.
#include <string>

#include "dm/discontinuity_mesh.h"
#include "raycast/ray_caster.h"
#include "render/image.h"

namespace penumbra {

/// Writes `path` (PNG): `image` tone-mapped with `exposure`, with every visible DM edge of `dm` drawn
/// over it. An edge point is visible when the camera ray through it first hits the edge's receiver
/// within a small relative distance. Throws OutputError if the file cannot be written (atomic: no partial
/// file).
void writeDmOverlay(const std::string& path, const Scene& scene, const RayCaster& caster, const CameraDesc& camera,
                    const Image& image, double exposure, const DiscontinuityMesh& dm);

}  // namespace penumbra
