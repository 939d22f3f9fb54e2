#include "render/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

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
void setColour(cairo_t* cr, size_t i, double alpha = 1) {
  static const double kPalette[][3] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                                       {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                                       {0.941, 0.894, 0.259}, {0.0, 0.0, 0.0}};
  const auto& c = kPalette[i % 8];
  cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha);
}

/// Tick positions of a logarithmic axis over [lo, hi]: 1, 2, 5 × 10^k (1 × 10^k alone over wide ranges).
std::vector<double> logTicks(double lo, double hi) {
  std::vector<double> t;
  const bool wide = hi / lo > 1e3;
  for (double p = std::pow(10.0, std::floor(std::log10(lo))); p <= hi * 1.0001; p *= 10)
    for (double m : {1.0, 2.0, 5.0}) {
      if (wide && m != 1.0) continue;
      const double v = m * p;
      if (v >= lo * 0.9999 && v <= hi * 1.0001) t.push_back(v);
    }
  return t;
}

/// One plot in the rectangle (ox, oy, spec.width, spec.height).
void draw(cairo_t* cr, const PlotSpec& spec, const std::vector<PlotSeries>& series, double ox, double oy) {
  const double w = spec.width, h = spec.height;
  const double left = 70, right = spec.legend ? 190 : 20, top = 40, bottom = 55;
  cairo_save(cr);
  cairo_translate(cr, ox, oy);
  cairo_rectangle(cr, 0, 0, w, h);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  // Data range (y from 0), padded.
  double x0 = INFINITY, x1 = -INFINITY, y1 = 0;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (spec.logX && !(s.x[i] > 0)) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.y[i])) y1 = std::max(y1, s.y[i]);
      if (i < s.yHi.size() && std::isfinite(s.yHi[i])) y1 = std::max(y1, s.yHi[i]);
    }
  for (const PlotLevel& l : spec.levels) y1 = std::max(y1, l.hi);
  if (spec.logX) {
    if (!(x1 > x0)) x0 = std::isfinite(x0) ? x0 / 2 : 1, x1 = std::isfinite(x1) ? x1 * 2 : 10;
    const double pad = std::pow(x1 / x0, 0.04);
    x0 /= pad, x1 *= pad;
  } else if (!(x1 > x0)) {
    x0 = std::isfinite(x0) ? x0 - 1 : 0, x1 = std::isfinite(x1) ? x1 + 1 : 1;
  }
  if (!(y1 > 0)) y1 = 1;
  y1 *= 1.08;
  const double pw = w - left - right, ph = h - top - bottom;
  auto px = [&](double x) {
    return spec.logX ? left + std::log(x / x0) / std::log(x1 / x0) * pw : left + (x - x0) / (x1 - x0) * pw;
  };
  auto py = [&](double y) { return top + ph - y / y1 * ph; };
  auto colour = [&](const PlotSeries& s, size_t k) { setColour(cr, s.colour >= 0 ? static_cast<size_t>(s.colour) : k); };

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
  std::vector<double> xt;
  if (spec.logX) {
    xt = logTicks(x0, x1);
  } else {
    const double xs = std::max(1.0, tickStep(x0, x1, 8));
    for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-12; x += xs) xt.push_back(x);
  }
  for (double x : xt) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, buf, &ext);
    if (spec.logX) {
      cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
      cairo_move_to(cr, px(x), top);
      cairo_line_to(cr, px(x), top + ph);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, px(x) - ext.width / 2, top + ph + 16);
    cairo_show_text(cr, buf);
  }
  // Reference levels: a grey band and a dashed line
  for (const PlotLevel& l : spec.levels) {
    cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.25);
    const double a = py(std::max(l.hi, l.y)), b = py(std::min(l.lo, l.y));
    cairo_rectangle(cr, left, a, pw, std::max(b - a, 1.0));
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    const double dash[] = {5, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, left, py(l.y));
    cairo_line_to(cr, left + pw, py(l.y));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_font_size(cr, 10);
    cairo_move_to(cr, left + 4, py(l.y) - 4);
    cairo_show_text(cr, l.label.c_str());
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
  // Series: band, line, spread bars, markers
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  auto usable = [&](const PlotSeries& s, size_t i) { return std::isfinite(s.y[i]) && (!spec.logX || s.x[i] > 0); };
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    if (s.bandLo.size() != s.x.size() || s.bandHi.size() != s.x.size()) continue;
    bool pen = false;
    for (size_t i = 0; i < s.x.size(); ++i)
      if (usable(s, i)) {
        if (!pen) cairo_move_to(cr, px(s.x[i]), py(s.bandHi[i]));
        else cairo_line_to(cr, px(s.x[i]), py(s.bandHi[i]));
        pen = true;
      }
    for (size_t i = s.x.size(); i-- > 0;)
      if (usable(s, i)) cairo_line_to(cr, px(s.x[i]), py(s.bandLo[i]));
    if (!pen) continue;
    cairo_close_path(cr);
    setColour(cr, s.colour >= 0 ? static_cast<size_t>(s.colour) : k, 0.2);
    cairo_fill(cr);
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    colour(s, k);
    cairo_set_line_width(cr, 2);
    if (s.dashed) {
      const double dash[] = {6, 4};
      cairo_set_dash(cr, dash, 2, 0);
    }
    bool pen = false;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s, i)) continue;
      if (!pen) cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      else cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
      pen = true;
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_width(cr, 1.2);
    for (size_t i = 0; i < s.x.size() && i < s.yLo.size() && i < s.yHi.size(); ++i) {
      if (!usable(s, i) || !(s.yHi[i] > s.yLo[i])) continue;
      cairo_move_to(cr, px(s.x[i]), py(s.yLo[i]));
      cairo_line_to(cr, px(s.x[i]), py(s.yHi[i]));
      cairo_move_to(cr, px(s.x[i]) - 3, py(s.yLo[i]));
      cairo_line_to(cr, px(s.x[i]) + 3, py(s.yLo[i]));
      cairo_move_to(cr, px(s.x[i]) - 3, py(s.yHi[i]));
      cairo_line_to(cr, px(s.x[i]) + 3, py(s.yHi[i]));
      cairo_stroke(cr);
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s, i)) continue;
      cairo_arc(cr, px(s.x[i]), py(s.y[i]), s.dashed ? 2.2 : 3.2, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_reset_clip(cr);
  // Legend
  if (spec.legend) {
    int row = 0;
    for (size_t k = 0; k < series.size(); ++k) {
      const PlotSeries& s = series[k];
      if (!s.legend) continue;
      const double ly = top + 10 + 22 * static_cast<double>(row++);
      colour(s, k);
      cairo_set_line_width(cr, 2);
      if (s.dashed) {
        const double dash[] = {6, 4};
        cairo_set_dash(cr, dash, 2, 0);
      }
      cairo_move_to(cr, left + pw + 16, ly);
      cairo_line_to(cr, left + pw + 40, ly);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, 12);
      cairo_move_to(cr, left + pw + 46, ly + 4);
      cairo_show_text(cr, s.label.c_str());
    }
  }
  cairo_restore(cr);
}

/// Writes `width` × `height` drawn by `paint` as SVG or PNG, atomically.
void writeFigure(const std::string& path, int width, int height, const std::function<void(cairo_t*)>& paint) {
  const bool svg = path.size() >= 4 && path.substr(path.size() - 4) == ".svg";
  writeFileAtomically(path, [&](const std::string& tmp) {
    cairo_surface_t* surface = svg ? cairo_svg_surface_create(tmp.c_str(), width, height)
                                   : cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(surface);
    paint(cr);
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

}  // namespace

void writeLinePlot(const std::string& path, const PlotSpec& spec, const std::vector<PlotSeries>& series) {
  writeFigure(path, spec.width, spec.height, [&](cairo_t* cr) { draw(cr, spec, series, 0, 0); });
}

void writePlotPanels(const std::string& path, const std::vector<PlotPanel>& panels) {
  int width = 0, height = 0;
  for (const PlotPanel& p : panels) width += p.spec.width, height = std::max(height, p.spec.height);
  writeFigure(path, std::max(width, 1), std::max(height, 1), [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    double x = 0;
    for (const PlotPanel& p : panels) {
      draw(cr, p.spec, p.series, x, 0);
      x += p.spec.width;
    }
  });
}

}  // namespace penumbra
