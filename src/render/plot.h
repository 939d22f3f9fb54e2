#pragma once
/// Line plots drawn with Cairo (SVG and PNG surfaces): the study's error-per-iteration figure and its
/// error–cost curves.
#include <string>
#include <vector>

namespace penumbra {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  /// Optional, the size of x: a vertical bar from yLo to yHi at each point (the spread over seeds).
  std::vector<double> yLo, yHi;
  /// Optional, the size of x: a shaded band from bandLo to bandHi along the line (an uncertainty).
  std::vector<double> bandLo, bandHi;
  bool dashed = false;
  int colour = -1;  ///< palette index; -1: the series' position
  bool legend = true;
};

/// A horizontal line at y with a shaded band [lo, hi] across the plot (a reference level).
struct PlotLevel {
  std::string label;
  double y = 0, lo = 0, hi = 0;
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  int width = 720, height = 440;  ///< points (SVG) / pixels (PNG)
  bool logX = false;              ///< logarithmic x axis (every x must be positive)
  bool legend = true;             ///< a legend at the right (its margin is left out when false)
  std::vector<PlotLevel> levels;
};

/// Draws the series as polylines with markers, axes with ticks, and a legend. Writes an SVG when `path`
/// ends in .svg, a PNG otherwise; atomically (core/atomic_file.h). Throws OutputError if it cannot.
void writeLinePlot(const std::string& path, const PlotSpec& spec, const std::vector<PlotSeries>& series);

/// One panel of a figure of several.
struct PlotPanel {
  PlotSpec spec;
  std::vector<PlotSeries> series;
};

/// Panels side by side in one figure (each its spec's width and height), as writeLinePlot.
void writePlotPanels(const std::string& path, const std::vector<PlotPanel>& panels);

}  // namespace penumbra
