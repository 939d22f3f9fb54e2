#include "render/solution_view.h"

#include <cairo.h>
#include <cairo-svg.h>

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "geometry/vec2.h"
#include "render/camera.h"

namespace penumbra {

RadianceFunction solutionRadiance(const Solver& solver, const std::vector<Rgb>& vertexValues) {
  return [&solver, &vertexValues](const SurfacePoint& sp) -> Rgb {
    if (!sp.frontFacing) return Rgb();
    return solver.radiosityAt(sp.polygon, sp.point, vertexValues) / M_PI;
  };
}

Image meshImage(const Scene& scene, const RayCaster& caster, const Mesh& mesh, const CameraDesc& camera,
                const Image& shaded, double exposure, int elementLimit) {
  // Leaf id at each pixel centre (-1 for background and back faces).
  const Camera cam(camera);
  const int w = camera.width, h = camera.height;
  std::vector<int> ids(static_cast<size_t>(w) * h, -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 d = cam.direction(x + 0.5, y + 0.5);
      const Hit hit = caster.closestHit(camera.position, d);
      if (hit.polygon < 0 || dot(d, scene.polygons[hit.polygon].normal) >= 0) continue;
      int e = mesh.locateLeaf(hit.polygon, hit.point);
      if (elementLimit > 0)
        while (e >= elementLimit) e = mesh.element(e).parent;
      ids[static_cast<size_t>(y) * w + x] = e;
    }
  // Outline where the leaf changes.
  Image out = shaded;
  const Rgb line = Rgb(0.9, 0.08, 0.04) * std::exp2(-exposure);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int id = ids[static_cast<size_t>(y) * w + x];
      const bool edge = (x + 1 < w && ids[static_cast<size_t>(y) * w + x + 1] != id) ||
                        (y + 1 < h && ids[static_cast<size_t>(y + 1) * w + x] != id);
      if (edge) out.at(x, y) = line;
    }
  return out;
}

namespace {

/// Draws the SVG of writeHierarchySvg into `file`; false when Cairo cannot write it.
bool drawHierarchySvg(const std::string& file, const Mesh& mesh, int polygon, double widthPx) {
  const Polygon& poly = mesh.scene().polygons[polygon];
  const AxisFrame frame = AxisFrame::oriented(poly.normal);  // seen from the front
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const Vec3& v : poly.vertices) {
    const Vec2 q = frame(v);
    lo[0] = std::min(lo[0], q[0]), hi[0] = std::max(hi[0], q[0]);
    lo[1] = std::min(lo[1], q[1]), hi[1] = std::max(hi[1], q[1]);
  }
  const double span = std::max(hi[0] - lo[0], 1e-300);
  const double scale = (widthPx - 20) / span;
  const double heightPx = (hi[1] - lo[1]) * scale + 20;
  auto px = [&](const Vec3& v) {
    const Vec2 q = frame(v);
    return Vec2{10 + (q[0] - lo[0]) * scale, 10 + (hi[1] - q[1]) * scale};
  };
  cairo_surface_t* surface = cairo_svg_surface_create(file.c_str(), widthPx, heightPx);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    return false;
  }
  cairo_t* cr = cairo_create(surface);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  auto trace = [&](const std::vector<Vec3>& pts) {
    for (size_t k = 0; k < pts.size(); ++k) {
      const auto p = px(pts[k]);
      if (k == 0) cairo_move_to(cr, p[0], p[1]);
      else cairo_line_to(cr, p[0], p[1]);
    }
    cairo_close_path(cr);
  };
  const double lineWidth = std::clamp(widthPx / 1600, 0.2, 1.0);
  for (int e : mesh.leaves()) {
    const Element& el = mesh.element(e);
    if (el.polygon != polygon || el.cornerCount < 3) continue;
    // A leaf's origin: that of the initial triangle it lies in (itself or an ancestor), else regular.
    ElementOrigin origin = ElementOrigin::Regular;
    for (int a = e; a >= 0 && origin == ElementOrigin::Regular; a = mesh.element(a).parent)
      if (mesh.element(a).origin == ElementOrigin::DmFace || mesh.element(a).origin == ElementOrigin::Fill)
        origin = mesh.element(a).origin;
    switch (origin) {
      case ElementOrigin::DmFace: cairo_set_source_rgb(cr, 0.98, 0.62, 0.25); break;
      case ElementOrigin::Fill: cairo_set_source_rgb(cr, 0.55, 0.85, 0.55); break;
      default: cairo_set_source_rgb(cr, 0.62, 0.78, 0.95); break;
    }
    trace(mesh.cornerPositions(e));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, lineWidth);
    cairo_stroke(cr);
  }
  const double dashes[] = {4.0 * lineWidth, 3.0 * lineWidth};
  cairo_set_dash(cr, dashes, 2, 0);
  cairo_set_source_rgb(cr, 0.45, 0.1, 0.6);
  cairo_set_line_width(cr, 1.5 * lineWidth);
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (el.polygon != polygon || el.shape != ElementShape::Cluster) continue;
    const std::vector<Vec3> outline = mesh.cornerPositions(e);
    if (outline.size() < 3) continue;
    trace(outline);
    cairo_stroke(cr);
  }
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const bool ok = cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(surface);
  return ok;
}

}  // namespace

void writeHierarchySvg(const std::string& path, const Mesh& mesh, int polygon, double widthPx) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    if (!drawHierarchySvg(tmp, mesh, polygon, widthPx)) throw OutputError(path, "cannot write the drawing");
  });
}

}  // namespace penumbra
