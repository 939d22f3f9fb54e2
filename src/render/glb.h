#pragma once
/// Export of a solved solution as glTF 2.0 binary (.glb), for web pages, game engines, Blender, three.js.
#include <string>

#include "radiosity/solver.h"

namespace penumbra {

/// The leaf mesh as one glTF 2.0 binary file: one node, one mesh, one triangle primitive (each leaf a fan
/// over its boundary, zero-area fan triangles skipped), with a KHR_materials_unlit material so viewers
/// show the vertex colours as computed. Vertex attributes, in the order writeSolutionPly writes vertices:
///  - POSITION (float, scene units, glTF's +y up as in our scenes), NORMAL (the polygon's unit normal);
///  - COLOR_0 (float, linear, in [0, 1]): the displayed radiance B/π × 2^exposure, clamped — viewers
///    encode it to sRGB, so it shows like image.png;
///  - _COLOR_SRGB (normalised unsigned byte VEC4, alpha 255): the same tone-mapped to 8-bit sRGB, the PLY's
///    red green blue;
///  - _RADIOSITY (float): the interpolated vertex radiosity in W/m², unclamped;
///  - _IRRADIANCE (float): the irradiance in W/m² the vertex receives, (B − Ke) / ρ per channel of its
///    polygon's material (0 where ρ is 0), for illuminance pictures (the viewer's lux).
/// Writes nothing partial: the bytes are assembled first.
void writeSolutionGlb(const std::string& path, const Solver& solver, double exposure);

}  // namespace penumbra
