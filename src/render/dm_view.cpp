#include "render/dm_view.h"

#include <cairo.h>

#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "render/cairo_png.h"
#include "render/camera.h"
#include "render/dm_svg.h"
#include "render/tonemap.h"

namespace penumbra {
void writeDmOverlay(const std::string& path, const Scene& scene, const RayCaster& caster, const CameraDesc& desc,
                    const Image& image, double exposure, const DiscontinuityMesh& dm) {
  const Camera cam(desc);
  const int w = desc.width, h = desc.height;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  // The image, tone-mapped, as the background.
  const std::vector<uint8_t> rgb = toneMap(image, exposure);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t* px = reinterpret_cast<uint32_t*>(data + y * stride) + x;
      const size_t i = 3 * (static_cast<size_t>(y) * w + x);
      *px = (uint32_t(rgb[i]) << 16) | (uint32_t(rgb[i + 1]) << 8) | uint32_t(rgb[i + 2]);
    }
  cairo_surface_mark_dirty(surface);
  cairo_t* cr = cairo_create(surface);
  cairo_set_line_width(cr, 1.0);
  const double diag = length(scene.bounds().diagonal());
  // Each edge in short pieces, each drawn when its midpoint is seen from the camera.
  for (const DmEdge3& e : dm.edges3D(false)) {
    const auto colour = dmEventColour(e.type);
    cairo_set_source_rgb(cr, colour[0], colour[1], colour[2]);
    const auto pa = cam.project(e.a), pb = cam.project(e.b);
    if (!pa || !pb) continue;
    const double lenPx = std::hypot((*pb)[0] - (*pa)[0], (*pb)[1] - (*pa)[1]);
    const int pieces = std::max(1, std::min(400, static_cast<int>(lenPx / 2)));
    for (int k = 0; k < pieces; ++k) {
      const double t0 = static_cast<double>(k) / pieces, t1 = static_cast<double>(k + 1) / pieces;
      const Vec3 mid = lerp(e.a, e.b, 0.5 * (t0 + t1));
      const Vec3 dir = mid - desc.position;
      const double dist = length(dir);
      const Hit hit = caster.closestHit(desc.position, dir / dist);
      if (hit.polygon != e.receiver || std::fabs(hit.t - dist) > 1e-4 * diag) continue;
      const auto p0 = cam.project(lerp(e.a, e.b, t0)), p1 = cam.project(lerp(e.a, e.b, t1));
      if (!p0 || !p1) continue;
      cairo_move_to(cr, (*p0)[0], (*p0)[1]);
      cairo_line_to(cr, (*p1)[0], (*p1)[1]);
      cairo_stroke(cr);
    }
  }
  cairo_destroy(cr);
  writeCairoPng(surface, path);
}

}  // namespace penumbra
