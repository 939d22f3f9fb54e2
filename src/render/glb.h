#pragma once
/// Export of a solved solution as glTF 2.0 binary (.glb), for web pages, game engines, Blender, three.js.
#include <string>

#include "radiosity/solver.h"

namespace penumbra {

/// The leaf mesh as one glTF 2.0 binary file: one node, one mesh, one triangle primitive (each leaf
/// triangulated over its boundary with every T-vertex a triangle vertex: triangulateLeafRing, no cracks), with a KHR_materials_unlit material so viewers
/// show the vertex colours as computed. The vertices and leaf boundaries are LeafMesh's (no T-junction), the
/// PLY's vertices in its order. Vertex attributes:
///  - POSITION (float, scene units, glTF's +y up as in our scenes), NORMAL (the polygon's unit normal);
///  - COLOR_0 (float, linear, in [0, 1]): the displayed radiance B/π × 2^exposure, clamped — viewers
///    encode it to sRGB, so it shows like image.png;
///  - _COLOR_SRGB (normalised unsigned byte VEC4, alpha 255): the same tone-mapped to 8-bit sRGB, the PLY's
///    red green blue;
///  - _RADIOSITY (float): the interpolated vertex radiosity in W/m², unclamped;
///  - _IRRADIANCE (float): the irradiance in W/m² the vertex receives, (B − Ke) / ρ per channel of its
///    polygon's material (0 where ρ is 0), for illuminance pictures (the viewer's lux);
///  - _ONE_SIDED (float): 1 on one-sided faces (seen from behind they are black and hide what lies beyond,
///    as in image.png), 0 on two-sided ones (their back is their twin, a coincident face of its own).
/// Writes nothing partial: the bytes are assembled first.
void writeSolutionGlb(const std::string& path, const Solver& solver, double exposure);

}  // namespace penumbra
