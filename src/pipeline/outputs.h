#pragma once
/// The output folder of a command and the names of the files in it. The commands create the folder only
/// once all input has been validated, so bad input leaves nothing behind.
#include <filesystem>
#include <string>

#include "core/error.h"

namespace penumbra {

/// Creates `dir` (and parents) if needed; throws OutputError naming it if that fails or it is a file.
inline std::string prepareOutputDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw OutputError(dir, "cannot create output folder" + (ec ? ": " + ec.message() : std::string()));
  return dir;
}

/// File names of the images of camera k: the first camera's are image.png, image.exr, mesh.png; the
/// others' carry the camera name (image_<name>.png, ...).
inline std::string cameraFile(const std::string& stem, int k, const std::string& cameraName,
                              const std::string& ext) {
  return k == 0 ? stem + ext : stem + "_" + cameraName + ext;
}

}  // namespace penumbra
