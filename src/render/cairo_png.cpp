#include "render/cairo_png.h"

#include <cairo.h>

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace penumbra {

void writeCairoPng(cairo_surface_t* surface, const std::string& path) {
  const std::string tmp = path + ".tmp";
  const cairo_status_t status = cairo_surface_write_to_png(surface, tmp.c_str());
  cairo_surface_destroy(surface);
  std::error_code ec;
  if (status != CAIRO_STATUS_SUCCESS) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path, 0, "cannot write image");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path, 0, "cannot write image: " + ec.message());
}

}  // namespace penumbra
