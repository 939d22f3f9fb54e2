#pragma once
/// Line plots drawn with Cairo (SVG and PNG surfaces): the study's error-per-iteration figure.
#include <string>
#include <vector>

namespace penumbra {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  int width = 720, height = 440;  ///< points (SVG) / pixels (PNG)
};

/// Draws the series as polylines with markers, axes with ticks, and a legend. Writes an SVG when `path`
/// ends in .svg, a PNG otherwise; atomically (core/atomic_file.h). Throws OutputError if it cannot.
void writeLinePlot(const std::string& path, const PlotSpec& spec, const std::vector<PlotSeries>& series);

}  // namespace penumbra
