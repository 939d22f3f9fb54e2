#include "core/error.h"
#include "scene/scene.h"

namespace penumbra {
// Temporary stub while the loader is written.
Scene loadScene(const std::string& path) { throw InputError(path, 0, "loader not implemented yet"); }
CameraDesc defaultCamera(const Scene&) { return {}; }
}  // namespace penumbra
