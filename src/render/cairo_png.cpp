#include "render/cairo_png.h"

#include <cairo.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace penumbra {

void writeCairoPng(cairo_surface_t* surface, const std::string& path) {
  try {
    writeFileAtomically(path, [&](const std::string& tmp) {
      const cairo_status_t status = cairo_surface_write_to_png(surface, tmp.c_str());
      if (status != CAIRO_STATUS_SUCCESS)
        throw OutputError(path, std::string("cannot write image: ") + cairo_status_to_string(status));
    });
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace penumbra
