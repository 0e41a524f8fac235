// Small helpers for writing self-contained HTML: escaping of user-supplied text, numbers,
// and inline SVG scatter plots.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "analyzer/json_util.h"

namespace graspscore {

// Text safe inside HTML elements and quoted attributes: & < > " ' become entities, control
// characters other than tab and newline are dropped, and bytes that are not valid UTF-8
// become U+FFFD.
std::string HtmlEscape(std::string_view text);

// One point of a scatter plot.
struct ScatterPoint {
  double x = 0;
  double y = 0;
  std::string colour;   // CSS colour, e.g. "#009E73"
  std::string shape;    // "circle", "square", "triangle" or "cross"
  std::string tooltip;  // plain text (escaped when written)
};

// A legend entry of a scatter plot.
struct ScatterLegend {
  std::string label;
  std::string colour;
  std::string shape;
};

struct ScatterPlot {
  std::string title;      // plain text
  std::string x_label;    // plain text
  std::string y_label;    // plain text
  bool log_x = false;     // logarithmic x axis (points with x ≤ 0 are left out)
  double y_max = 0;       // y axis top; points above are drawn at the top as triangles (0: auto)
  std::vector<double> x_rules;  // dashed vertical lines (thresholds)
  std::vector<double> y_rules;  // dashed horizontal lines
  std::vector<ScatterPoint> points;
  std::vector<ScatterLegend> legend;
  int width_px = 560;
  int height_px = 340;
};

// The plot as an inline <svg> element (text escaped, deterministic output).
std::string ScatterSvg(const ScatterPlot& plot);

}  // namespace graspscore
