// A small hand-written SVG scatter plot for study reports: axes with ticks and labels (x
// optionally logarithmic), one colour per group with a legend, each point labelled, and an
// optional front (e.g. the Pareto front) drawn as a dashed staircase through ringed points.
// Returns the <svg> element as a string, so an HTML report can inline it as is; SvgDocument
// makes it a standalone .svg file.
#pragma once

#include <string>
#include <vector>

namespace mdvae {

struct PlotPoint {
  double x = 0, y = 0;
  std::string label;  // printed beside the point
  std::string group;  // colour and legend entry
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false;  // points with x <= 0 are left out on a log axis
  int width = 720, height = 480;
};

// front: indices into points (by increasing x) to join and ring; may be empty.
std::string ScatterPlotSvg(const std::vector<PlotPoint>& points, const PlotOptions& options,
                           const std::vector<size_t>& front = {});

// The XML declaration + `svg_element`: what a standalone .svg file holds.
std::string SvgDocument(const std::string& svg_element);

// Escapes &, <, >, " for SVG / XML text and attribute values.
std::string XmlEscape(const std::string& text);

// "Nice" tick values covering [lo, hi] on a linear axis (1, 2, 5 x 10^k steps, about `count`).
std::vector<double> LinearTicks(double lo, double hi, int count = 5);

}  // namespace mdvae
