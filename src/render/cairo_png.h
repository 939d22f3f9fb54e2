#pragma once
/// Writing a Cairo image surface as PNG, atomically (render-internal: the pictures drawn with Cairo).
#include <string>

typedef struct _cairo_surface cairo_surface_t;

namespace penumbra {

/// Writes `surface` to `path` beside the target then renames it into place (no half-written file);
/// destroys the surface. Throws OutputError(path) when the file cannot be written (core/atomic_file.h).
void writeCairoPng(cairo_surface_t* surface, const std::string& path);

}  // namespace penumbra
