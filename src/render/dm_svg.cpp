#include "render/dm_svg.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/atomic_file.h"
#include "core/error.h"

namespace penumbra {

std::array<double, 3> dmEventColour(DmEventType t) {
  switch (t) {
    case DmEventType::kBoundary: return {0, 0, 0};
    case DmEventType::kVE: return {0.85, 0.1, 0.1};
    case DmEventType::kEV: return {0.1, 0.35, 0.9};
    case DmEventType::kEVNonSource: return {0.1, 0.65, 0.2};
    case DmEventType::kEEE: return {0.8, 0.1, 0.8};
    case DmEventType::kDegenerate: return {0.95, 0.55, 0.0};
  }
  return {0, 0, 0};
}

void writeDmSvg(const std::string& path, const DiscontinuityMesh& dm, int lightIndex, int receiverIndex,
                double widthPx) {
  PENUMBRA_CHECK(lightIndex >= 0 && lightIndex < static_cast<int>(dm.lights().size()), "writeDmSvg: no such light");
  const DmLight& l = dm.lights()[lightIndex];
  PENUMBRA_CHECK(receiverIndex >= 0 && receiverIndex < static_cast<int>(l.receivers.size()),
                 "writeDmSvg: no such receiver");
  const DmReceiver& r = l.receivers[receiverIndex];
  // The page: the receiver's 2D bounds, scaled to widthPx with a margin
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const Vec3& v : dm.scene().polygons[r.polygon].vertices) {
    const auto q = r.to2D(v);
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  }
  const double w = std::max(hi[0] - lo[0], 1e-12), h = std::max(hi[1] - lo[1], 1e-12);
  const double margin = 10, s = (widthPx - 2 * margin) / w;
  const double heightPx = h * s + 2 * margin;
  writeFileAtomically(path, [&](const std::string& tmp) {
    cairo_surface_t* surface = cairo_svg_surface_create(tmp.c_str(), widthPx, heightPx);
    if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(surface);
      throw OutputError(path, "cannot write the drawing");
    }
    cairo_t* cr = cairo_create(surface);
    auto move = [&](const Vec2& q, bool line) {
      const double x = margin + (q[0] - lo[0]) * s, y = heightPx - margin - (q[1] - lo[1]) * s;
      line ? cairo_line_to(cr, x, y) : cairo_move_to(cr, x, y);
    };
    // Faces: lit pale yellow, umbra dark grey, penumbra grey by visible fraction, tinted per structure
    for (const DmFace& f : r.faces) {
      double c[3];
      if (f.shade == DmShade::kLit) c[0] = 1, c[1] = 0.97, c[2] = 0.8;
      else if (f.shade == DmShade::kUmbra) c[0] = c[1] = c[2] = 0.25;
      else {
        size_t hsh = 0;
        for (const VisiblePolygon& p : f.backprojection.structure().polygons)
          for (const VertexLabel& lb : p.outer.labels) hsh = hsh * 1000003u + std::hash<std::string>()(toString(lb));
        const double g = 0.35 + 0.55 * f.visibleFraction;
        for (int k = 0; k < 3; ++k)
          c[k] = std::clamp(g + 0.08 * ((static_cast<double>((hsh >> (8 * k)) & 255) / 255) - 0.5), 0.0, 1.0);
      }
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      for (const auto& t : f.triangles) {
        move(t[0], false);
        move(t[1], true);
        move(t[2], true);
        cairo_close_path(cr);
      }
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.3);
      cairo_stroke(cr);
    }
    // Edges coloured by event type
    cairo_set_line_width(cr, 0.8);
    for (const DmEdge2& e : r.edges) {
      const auto c = dmEventColour(l.edgeType(e));
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      move(e.a, false);
      move(e.b, true);
      cairo_stroke(cr);
    }
    cairo_destroy(cr);
    cairo_surface_finish(surface);
    const bool ok = cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS;
    cairo_surface_destroy(surface);
    if (!ok) throw OutputError(path, "cannot write the drawing");
  });
}

}  // namespace penumbra
