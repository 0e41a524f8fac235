#include "renders/html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graspscore {
namespace {

std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", v);
  return s;
}

// A marker of a scatter point at (x, y) px.
std::string Marker(const std::string& shape, double x, double y, const std::string& colour) {
  const std::string c = HtmlEscape(colour);
  const double r = 4.0;
  if (shape == "square")
    return "<rect x=\"" + Num(x - r) + "\" y=\"" + Num(y - r) + "\" width=\"" + Num(2 * r) +
           "\" height=\"" + Num(2 * r) + "\" fill=\"" + c + "\"/>";
  if (shape == "triangle")
    return "<polygon points=\"" + Num(x) + "," + Num(y - r - 1) + " " + Num(x - r - 1) + "," +
           Num(y + r) + " " + Num(x + r + 1) + "," + Num(y + r) + "\" fill=\"" + c + "\"/>";
  if (shape == "cross")
    return "<path d=\"M" + Num(x - r) + " " + Num(y - r) + "L" + Num(x + r) + " " + Num(y + r) +
           "M" + Num(x - r) + " " + Num(y + r) + "L" + Num(x + r) + " " + Num(y - r) +
           "\" stroke=\"" + c + "\" stroke-width=\"2\"/>";
  return "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) + "\" r=\"" + Num(r) + "\" fill=\"" + c +
         "\" fill-opacity=\"0.8\"/>";
}

// "Nice" tick values covering [lo, hi].
std::vector<double> LinearTicks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) {
      step = f * mag;
      break;
    }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

// The points a plot can draw: finite, and positive on a logarithmic x axis.
std::vector<const ScatterPoint*> DrawablePoints(const ScatterPlot& plot) {
  std::vector<const ScatterPoint*> shown;
  for (const ScatterPoint& p : plot.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && (!plot.log_x || p.x > 0)) shown.push_back(&p);
  return shown;
}

// The ranges of a plot's axes: x in [x_lo, x_hi], y in [0, y_hi].
struct AxisRanges {
  double x_lo = 0;
  double x_hi = 1;
  double y_hi = 1;
};

// x over the points and the vertical rules, y up to the highest point (or y_max when set);
// without points, a default x range.
AxisRanges DataRanges(const ScatterPlot& plot, const std::vector<const ScatterPoint*>& shown) {
  AxisRanges r{plot.log_x ? 0.1 : 0.0, plot.log_x ? 10.0 : 1.0, plot.y_max};
  if (shown.empty()) return r;
  r.x_lo = r.x_hi = shown.front()->x;
  double y_top = 0;
  for (const ScatterPoint* p : shown) {
    r.x_lo = std::min(r.x_lo, p->x);
    r.x_hi = std::max(r.x_hi, p->x);
    y_top = std::max(y_top, p->y);
  }
  for (double rule : plot.x_rules)
    if (!plot.log_x || rule > 0) {
      r.x_lo = std::min(r.x_lo, rule);
      r.x_hi = std::max(r.x_hi, rule);
    }
  if (r.y_hi <= 0) r.y_hi = y_top;
  return r;
}

// The data's ranges with room: y up to the horizontal rules (automatic top only) and 5 %
// above, x padded by 4 % and from 0 at most, or out to whole decades on a logarithmic axis.
AxisRanges PlotRanges(const ScatterPlot& plot, const std::vector<const ScatterPoint*>& shown) {
  AxisRanges r = DataRanges(plot, shown);
  for (double rule : plot.y_rules) r.y_hi = std::max(r.y_hi, plot.y_max > 0 ? 0.0 : rule);
  if (!(r.y_hi > 0)) r.y_hi = 1;
  r.y_hi *= 1.05;
  if (plot.log_x) {
    r.x_lo = std::pow(10.0, std::floor(std::log10(r.x_lo)));
    r.x_hi = std::pow(10.0, std::ceil(std::log10(r.x_hi)));
    if (r.x_hi <= r.x_lo) r.x_hi = 10 * r.x_lo;
  } else {
    if (!(r.x_hi > r.x_lo)) r.x_hi = r.x_lo + 1;
    const double pad = 0.04 * (r.x_hi - r.x_lo);
    r.x_lo = std::min(0.0, r.x_lo - pad);
    r.x_hi += pad;
  }
  return r;
}

// Where a plot's values fall in its SVG: the plot area inside fixed margins [px].
struct PlotFrame {
  PlotFrame(const ScatterPlot& plot, const AxisRanges& ranges)
      : W(plot.width_px), H(plot.height_px), log_x(plot.log_x), r(ranges) {}

  // Pixel x of a value on the x axis.
  double X(double x) const {
    const double t = log_x ? (std::log10(x) - std::log10(r.x_lo)) /
                                 (std::log10(r.x_hi) - std::log10(r.x_lo))
                           : (x - r.x_lo) / (r.x_hi - r.x_lo);
    return left + t * pw;
  }
  // Pixel y of a value on the y axis (values above the top at the top).
  double Y(double y) const { return top + ph - std::min(y, r.y_hi) / r.y_hi * ph; }

  const double W, H;  // the whole SVG
  static constexpr double left = 62, right = 12, top = 28, bottom = 46;
  const double pw = W - left - right, ph = H - top - bottom;  // the plot area
  const bool log_x;
  const AxisRanges r;
};

// The <svg> element's opening, the plot area and the title.
std::string OpenSvg(const ScatterPlot& plot, const PlotFrame& f) {
  std::string s = "<svg class=\"plot\" width=\"" + Num(f.W) +
                  "\" height=\"" + Num(f.H) + "\" viewBox=\"0 0 " + Num(f.W) + " " + Num(f.H) +
                  "\" role=\"img\" aria-label=\"" + HtmlEscape(plot.title) + "\">\n";
  s += "<rect x=\"" + Num(f.left) + "\" y=\"" + Num(f.top) + "\" width=\"" + Num(f.pw) +
       "\" height=\"" + Num(f.ph) + "\" fill=\"#ffffff\" stroke=\"#888888\"/>\n";
  s += "<text x=\"" + Num(f.left) + "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" +
       HtmlEscape(plot.title) + "</text>\n";
  return s;
}

// Tick marks and their values on both axes (decades on a logarithmic x axis).
std::string TicksSvg(const PlotFrame& f) {
  std::vector<double> xt;
  if (f.log_x) {
    for (double t = f.r.x_lo; t <= f.r.x_hi * 1.0001; t *= 10) xt.push_back(t);
  } else {
    xt = LinearTicks(f.r.x_lo, f.r.x_hi);
  }
  std::string s;
  for (double t : xt) {
    const double x = f.X(t);
    s += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(f.top + f.ph) + "\" x2=\"" + Num(x) +
         "\" y2=\"" + Num(f.top + f.ph + 4) + "\" stroke=\"#888888\"/><text x=\"" + Num(x) +
         "\" y=\"" + Num(f.top + f.ph + 16) + "\" font-size=\"11\" text-anchor=\"middle\">" +
         FormatSig(t, 3) + "</text>\n";
  }
  for (double t : LinearTicks(0, f.r.y_hi)) {
    const double y = f.Y(t);
    s += "<line x1=\"" + Num(f.left - 4) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(f.left) +
         "\" y2=\"" + Num(y) + "\" stroke=\"#888888\"/><text x=\"" + Num(f.left - 6) +
         "\" y=\"" + Num(y + 4) + "\" font-size=\"11\" text-anchor=\"end\">" + FormatSig(t, 3) +
         "</text>\n";
  }
  return s;
}

// The axis labels: x below the plot, y turned along the left side.
std::string AxisLabelsSvg(const ScatterPlot& plot, const PlotFrame& f) {
  return "<text x=\"" + Num(f.left + f.pw / 2) + "\" y=\"" + Num(f.H - 8) +
         "\" font-size=\"12\" text-anchor=\"middle\">" + HtmlEscape(plot.x_label) + "</text>\n" +
         "<text x=\"14\" y=\"" + Num(f.top + f.ph / 2) +
         "\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 14 " +
         Num(f.top + f.ph / 2) + ")\">" + HtmlEscape(plot.y_label) + "</text>\n";
}

// The dashed threshold lines that fall inside the plot.
std::string RulesSvg(const ScatterPlot& plot, const PlotFrame& f) {
  std::string s;
  for (double r : plot.x_rules)
    if ((!plot.log_x || r > 0) && r >= f.r.x_lo && r <= f.r.x_hi)
      s += "<line x1=\"" + Num(f.X(r)) + "\" y1=\"" + Num(f.top) + "\" x2=\"" + Num(f.X(r)) +
           "\" y2=\"" + Num(f.top + f.ph) + "\" stroke=\"#444444\" stroke-dasharray=\"4 3\"/>\n";
  for (double r : plot.y_rules)
    if (r <= f.r.y_hi)
      s += "<line x1=\"" + Num(f.left) + "\" y1=\"" + Num(f.Y(r)) + "\" x2=\"" +
           Num(f.left + f.pw) + "\" y2=\"" + Num(f.Y(r)) +
           "\" stroke=\"#444444\" stroke-dasharray=\"4 3\"/>\n";
  return s;
}

// The points with their tooltips; points above the top are drawn there as triangles.
std::string PointsSvg(const std::vector<const ScatterPoint*>& shown, const PlotFrame& f) {
  std::string s;
  for (const ScatterPoint* p : shown) {
    const bool clipped = p->y > f.r.y_hi;
    s += "<g>" + Marker(clipped ? "triangle" : p->shape, f.X(p->x), f.Y(p->y), p->colour) +
         "<title>" + HtmlEscape(p->tooltip) + "</title></g>\n";
  }
  return s;
}

// The legend, top right inside the plot.
std::string LegendSvg(const std::vector<ScatterLegend>& legend, const PlotFrame& f) {
  std::string s;
  double ly = f.top + 14;
  for (const ScatterLegend& l : legend) {
    const double lx = f.left + f.pw - 130;
    s += Marker(l.shape, lx, ly - 4, l.colour) + "<text x=\"" + Num(lx + 10) + "\" y=\"" +
         Num(ly) + "\" font-size=\"11\">" + HtmlEscape(l.label) + "</text>\n";
    ly += 15;
  }
  return s;
}

}  // namespace

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const size_t n = Utf8Length(text, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
      continue;
    }
    if (n > 1) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    const char c = text[i++];
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      case '\t':
      case '\n': out += c; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7F) out += c;
    }
  }
  return out;
}

std::string ScatterSvg(const ScatterPlot& plot) {
  const std::vector<const ScatterPoint*> shown = DrawablePoints(plot);
  const PlotFrame frame(plot, PlotRanges(plot, shown));
  return OpenSvg(plot, frame) + TicksSvg(frame) + AxisLabelsSvg(plot, frame) +
         RulesSvg(plot, frame) + PointsSvg(shown, frame) + LegendSvg(plot.legend, frame) +
         "</svg>\n";
}

}  // namespace graspscore
