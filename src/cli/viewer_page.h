#pragma once
/// The browser viewer's page (`penumbra view`): one HTML file with its script, which loads three.js
/// from ./three/ (copied beside it) through an import map and the solution from ../solution.glb.
#include <string>

namespace penumbra::cli {

/// index.html with `configJson` (a JSON object: name, exposure, efficacy, cameras, glb) embedded as
/// window.PENUMBRA. URL parameters: `camera=K` starts from camera K, `ui=0` hides the controls and the
/// legend (for screenshots), `display=lux` starts in false-colour illuminance.
std::string viewerPage(const std::string& configJson);

}  // namespace penumbra::cli
