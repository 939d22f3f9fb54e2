#include "study/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace penumbra {
namespace {

/// "Nice" tick step (1, 2 or 5 × 10^k) for about `count` ticks over [lo, hi].
double tickStep(double lo, double hi, int count) {
  const double raw = (hi - lo) / std::max(count, 1);
  if (!(raw > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : (m < 3.5 ? 2 : (m < 7.5 ? 5 : 10))) * p;
}

/// A colour-blind-safe palette (Okabe & Ito 2008).
void setColour(cairo_t* cr, size_t i) {
  static const double kPalette[][3] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                                       {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                                       {0.941, 0.894, 0.259}, {0.0, 0.0, 0.0}};
  const auto& c = kPalette[i % 8];
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
}

void draw(cairo_t* cr, const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  const double w = spec.width, h = spec.height;
  const double left = 70, right = 190, top = 40, bottom = 55;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Data range (y from 0), padded.
  double x0 = INFINITY, x1 = -INFINITY, y1 = 0;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.y[i])) y1 = std::max(y1, s.y[i]);
    }
  if (!(x1 > x0)) x0 = std::isfinite(x0) ? x0 - 1 : 0, x1 = std::isfinite(x1) ? x1 + 1 : 1;
  if (!(y1 > 0)) y1 = 1;
  y1 *= 1.08;
  const double pw = w - left - right, ph = h - top - bottom;
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto py = [&](double y) { return top + ph - y / y1 * ph; };

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  // Grid and ticks
  cairo_set_font_size(cr, 11);
  cairo_set_line_width(cr, 1);
  const double ys = tickStep(0, y1, 6);
  for (double y = 0; y <= y1 + 1e-12; y += ys) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, left, py(y));
    cairo_line_to(cr, left + pw, py(y));
    cairo_stroke(cr);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", y);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, buf, &ext);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, left - 6 - ext.width, py(y) + ext.height / 2);
    cairo_show_text(cr, buf);
  }
  const double xs = std::max(1.0, tickStep(x0, x1, 8));
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-12; x += xs) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, buf, &ext);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, px(x) - ext.width / 2, top + ph + 16);
    cairo_show_text(cr, buf);
  }
  // Axes
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, left, top);
  cairo_line_to(cr, left, top + ph);
  cairo_line_to(cr, left + pw, top + ph);
  cairo_stroke(cr);
  // Labels and title
  cairo_set_font_size(cr, 13);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, spec.xLabel.c_str(), &ext);
  cairo_move_to(cr, left + pw / 2 - ext.width / 2, h - 14);
  cairo_show_text(cr, spec.xLabel.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, spec.yLabel.c_str(), &ext);
  cairo_move_to(cr, 20, top + ph / 2 + ext.width / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, spec.yLabel.c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 15);
  cairo_move_to(cr, left, 24);
  cairo_show_text(cr, spec.title.c_str());
  // Series
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    setColour(cr, k);
    cairo_set_line_width(cr, 2);
    bool pen = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      if (!pen) cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      else cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
      pen = true;
    }
    cairo_stroke(cr);
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      cairo_arc(cr, px(s.x[i]), py(s.y[i]), 3.2, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    // Legend entry
    const double ly = top + 10 + 22 * static_cast<double>(k);
    cairo_move_to(cr, left + pw + 16, ly);
    cairo_line_to(cr, left + pw + 40, ly);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 12);
    cairo_move_to(cr, left + pw + 46, ly + 4);
    cairo_show_text(cr, s.label.c_str());
  }
}

}  // namespace

void writeLinePlot(const std::string& path, const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  const bool svg = path.size() >= 4 && path.substr(path.size() - 4) == ".svg";
  writeFileAtomically(path, [&](const std::string& tmp) {
    cairo_surface_t* surface = svg ? cairo_svg_surface_create(tmp.c_str(), spec.width, spec.height)
                                   : cairo_image_surface_create(CAIRO_FORMAT_RGB24, spec.width, spec.height);
    cairo_t* cr = cairo_create(surface);
    draw(cr, spec, series);
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    cairo_status_t status = svg ? cairo_surface_status(surface) : cairo_surface_write_to_png(surface, tmp.c_str());
    cairo_surface_finish(surface);  // the SVG file is complete here
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
    cairo_surface_destroy(surface);
    if (status != CAIRO_STATUS_SUCCESS)
      throw OutputError(path, std::string("cannot write plot: ") + cairo_status_to_string(status));
  });
}

}  // namespace penumbra
