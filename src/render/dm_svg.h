#pragma once
/// One receiver's discontinuity mesh drawn in its own 2D frame (Cairo SVG): what `penumbra dm --out`
/// writes per receiver, and the event colours of every DM drawing (dm_view.h's overlay too). The DM only
/// exposes its faces and edges; the drawings are render's.
#include <array>
#include <string>

#include "dm/discontinuity_mesh.h"

namespace penumbra {

/// Colour of an event type in the DM's drawings (RGB in [0, 1]): boundary black, VE red, EV blue,
/// non-source EV green, EEE magenta, degenerate orange.
std::array<double, 3> dmEventColour(DmEventType t);

/// Writes `path` (SVG, `widthPx` wide, the receiver's aspect): the faces of receiver `receiverIndex` of
/// light `lightIndex` (indices into dm.lights() and its receivers; a contract) shaded lit pale yellow,
/// umbra dark grey, penumbra grey by visible fraction and tinted per distinct structure, the
/// discontinuity edges coloured by event type (dmEventColour). Atomic; throws OutputError if the file
/// cannot be written.
void writeDmSvg(const std::string& path, const DiscontinuityMesh& dm, int lightIndex, int receiverIndex,
                double widthPx = 800);

}  // namespace penumbra
