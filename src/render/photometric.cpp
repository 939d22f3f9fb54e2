#include "render/photometric.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "render/cairo_png.h"
#include "scene/scene.h"

namespace penumbra {

double illuminanceLux(const Rgb& irradiance) { return kDefaultLuminousEfficacy * luminanceWeighted(irradiance); }
double luminanceCdM2(const Rgb& radiance) { return kDefaultLuminousEfficacy * luminanceWeighted(radiance); }

double LogScale::position(double v) const {
  if (!(v > lo)) return 0;
  return std::min(1.0, std::log10(v / lo) / std::log10(hi / lo));
}

LogScale logScaleFor(const std::vector<double>& values) {
  std::vector<double> positive;
  for (double v : values)
    if (v > 0 && std::isfinite(v)) positive.push_back(v);
  LogScale s;
  if (positive.empty()) return s;
  // The decade above the 90th percentile, three decades down
  const size_t k = std::min(positive.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(positive.size())));
  std::nth_element(positive.begin(), positive.begin() + static_cast<std::ptrdiff_t>(k), positive.end());
  s.hi = std::pow(10.0, std::ceil(std::log10(positive[k])));
  s.lo = s.hi * 1e-3;
  return s;
}

Rgb falseColourRamp(double t) {
  // Knots of the ramp: dark blue, blue, cyan, green, yellow, red, white
  static const double kKnots[][3] = {{0.0, 0.0, 0.3}, {0.0, 0.2, 1.0}, {0.0, 0.9, 1.0}, {0.1, 0.8, 0.1},
                                     {1.0, 0.95, 0.0}, {1.0, 0.1, 0.0}, {1.0, 1.0, 1.0}};
  constexpr int kLast = 6;
  t = std::clamp(t, 0.0, 1.0) * kLast;
  const int i = std::min(kLast - 1, static_cast<int>(t));
  const double f = t - i;
  return Rgb(kKnots[i][0] + f * (kKnots[i + 1][0] - kKnots[i][0]), kKnots[i][1] + f * (kKnots[i + 1][1] - kKnots[i][1]),
             kKnots[i][2] + f * (kKnots[i + 1][2] - kKnots[i][2]));
}

void writeFalseColourPng(const std::string& path, int width, int height, const std::vector<double>& values,
                         const LogScale& scale, const std::string& unit) {
  PENUMBRA_CHECK(values.size() == static_cast<size_t>(width) * static_cast<size_t>(height),
                 "false-colour image: values do not match the size");
  const int legend = 110;  // px to the right of the picture
  const int w = width + legend, h = std::max(height, 160);
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_surface_flush(surface);
  // The picture, pixel by pixel
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  auto byte = [](double c) { return static_cast<uint32_t>(std::lround(255 * std::clamp(c, 0.0, 1.0))); };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Rgb c = falseColourRamp(scale.position(values[static_cast<size_t>(y) * width + x]));
      *(reinterpret_cast<uint32_t*>(data + y * stride) + x) = (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
    }
  cairo_surface_mark_dirty(surface);
  // The legend: the ramp bottom (lo) to top (hi), a label per decade, the unit on top
  const double barX = width + 12, barW = 18, barTop = 24, barBottom = h - 14;
  for (int y = static_cast<int>(barTop); y < static_cast<int>(barBottom); ++y) {
    const Rgb c = falseColourRamp((barBottom - y) / (barBottom - barTop));
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, barX, y, barW, 1);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, barX + 0.5, barTop + 0.5, barW, barBottom - barTop - 1);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  const int decades = static_cast<int>(std::lround(std::log10(scale.hi / scale.lo)));
  for (int d = 0; d <= decades; ++d) {
    const double v = scale.lo * std::pow(10.0, d);
    const double y = barBottom - (barBottom - barTop) * d / std::max(1, decades);
    cairo_move_to(cr, barX + barW, y);
    cairo_line_to(cr, barX + barW + 5, y);
    cairo_stroke(cr);
    char label[32];
    std::snprintf(label, sizeof label, d == decades ? "≥%g" : "%g", v);
    cairo_move_to(cr, barX + barW + 8, y + 4);
    cairo_show_text(cr, label);
  }
  cairo_move_to(cr, barX - 4, 15);
  cairo_show_text(cr, unit.c_str());
  cairo_destroy(cr);
  writeCairoPng(surface, path);
}

void writeLuminancePng(const std::string& path, const Image& radiance) {
  std::vector<double> l(radiance.pixels.size());
  for (size_t i = 0; i < l.size(); ++i) l[i] = luminanceCdM2(radiance.pixels[i]);
  writeFalseColourPng(path, radiance.width, radiance.height, l, logScaleFor(l), "cd/m²");
}

}  // namespace penumbra
