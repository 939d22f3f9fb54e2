#pragma once
/// The browser viewer's page (`penumbra view`): one self-contained HTML file. three.js's modules and the
/// solution are embedded in it (base64), so it runs from a file:// URL with no server and no network.
#include <cstdint>
#include <string>
#include <vector>

namespace penumbra::cli {

/// A file embedded in the page as <script type="text/plain" id="ID">base64</script>.
struct EmbeddedFile {
  std::string id;     ///< three-core, three-module, gltf-loader, buffer-geometry-utils, skeleton-utils,
                      ///< orbit-controls (the three.js files), solution-glb
  std::string bytes;  ///< the file's contents
};

/// RFC 4648 base64 of `bytes`, with padding.
std::string base64(const std::string& bytes);

/// index.html with `configJson` (a JSON object: name, exposure, efficacy, cameras) embedded as
/// window.PENUMBRA and `files`. URL parameters: `camera=K` starts from camera K, `ui=0` hides the
/// controls and the legend (for screenshots), `display=lux` starts in false-colour illuminance.
std::string viewerPage(const std::string& configJson, const std::vector<EmbeddedFile>& files);

}  // namespace penumbra::cli
