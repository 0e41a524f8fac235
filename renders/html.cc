#include "renders/html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graspscore {
namespace {

// Length of the valid UTF-8 sequence starting at s[i], or 0.
size_t Utf8Length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  size_t n = 0;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c >= 0xE0 && c <= 0xEF) n = 3;
  else if (c >= 0xF0 && c <= 0xF4) n = 4;
  else return 0;
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((b(i + k) & 0xC0) != 0x80) return 0;
  // Overlong forms, surrogates and code points above U+10FFFF.
  if (n == 3 && c == 0xE0 && b(i + 1) < 0xA0) return 0;
  if (n == 3 && c == 0xED && b(i + 1) >= 0xA0) return 0;
  if (n == 4 && c == 0xF0 && b(i + 1) < 0x90) return 0;
  if (n == 4 && c == 0xF4 && b(i + 1) >= 0x90) return 0;
  return n;
}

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

std::string FormatSig(double v, int digits) {
  if (std::isnan(v)) return "\xE2\x80\x93";
  if (std::isinf(v)) return v > 0 ? "\xE2\x88\x9E" : "\xE2\x88\x92\xE2\x88\x9E";
  char s[48];
  std::snprintf(s, sizeof s, "%.*g", digits, v);
  return s;
}

std::string FormatFixed(double v, int decimals) {
  if (std::isnan(v)) return "\xE2\x80\x93";
  if (std::isinf(v)) return v > 0 ? "\xE2\x88\x9E" : "\xE2\x88\x92\xE2\x88\x9E";
  char s[64];
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}

std::string ScatterSvg(const ScatterPlot& plot) {
  const double W = plot.width_px, H = plot.height_px;
  const double left = 62, right = 12, top = 28, bottom = 46;
  const double pw = W - left - right, ph = H - top - bottom;

  // Axis ranges.
  std::vector<const ScatterPoint*> shown;
  for (const ScatterPoint& p : plot.points)
    if (std::isfinite(p.x) && std::isfinite(p.y) && (!plot.log_x || p.x > 0)) shown.push_back(&p);
  double x_lo = plot.log_x ? 0.1 : 0.0, x_hi = plot.log_x ? 10.0 : 1.0;
  double y_hi = plot.y_max;
  if (!shown.empty()) {
    x_lo = x_hi = shown.front()->x;
    double y_top = 0;
    for (const ScatterPoint* p : shown) {
      x_lo = std::min(x_lo, p->x);
      x_hi = std::max(x_hi, p->x);
      y_top = std::max(y_top, p->y);
    }
    for (double r : plot.x_rules)
      if (!plot.log_x || r > 0) {
        x_lo = std::min(x_lo, r);
        x_hi = std::max(x_hi, r);
      }
    if (y_hi <= 0) y_hi = y_top;
  }
  for (double r : plot.y_rules) y_hi = std::max(y_hi, plot.y_max > 0 ? 0.0 : r);
  if (!(y_hi > 0)) y_hi = 1;
  y_hi *= 1.05;
  if (plot.log_x) {
    x_lo = std::pow(10.0, std::floor(std::log10(x_lo)));
    x_hi = std::pow(10.0, std::ceil(std::log10(x_hi)));
    if (x_hi <= x_lo) x_hi = 10 * x_lo;
  } else {
    if (!(x_hi > x_lo)) x_hi = x_lo + 1;
    const double pad = 0.04 * (x_hi - x_lo);
    x_lo = std::min(0.0, x_lo - pad);
    x_hi += pad;
  }
  const auto sx = [&](double x) {
    const double t = plot.log_x ? (std::log10(x) - std::log10(x_lo)) / (std::log10(x_hi) - std::log10(x_lo))
                                : (x - x_lo) / (x_hi - x_lo);
    return left + t * pw;
  };
  const auto sy = [&](double y) { return top + ph - std::min(y, y_hi) / y_hi * ph; };

  std::string s = "<svg class=\"plot\" width=\"" + Num(W) +
                  "\" height=\"" + Num(H) + "\" viewBox=\"0 0 " + Num(W) + " " + Num(H) +
                  "\" role=\"img\" aria-label=\"" + HtmlEscape(plot.title) + "\">\n";
  s += "<rect x=\"" + Num(left) + "\" y=\"" + Num(top) + "\" width=\"" + Num(pw) + "\" height=\"" +
       Num(ph) + "\" fill=\"#ffffff\" stroke=\"#888888\"/>\n";
  s += "<text x=\"" + Num(left) + "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" +
       HtmlEscape(plot.title) + "</text>\n";
  // Ticks.
  std::vector<double> xt;
  if (plot.log_x) {
    for (double t = x_lo; t <= x_hi * 1.0001; t *= 10) xt.push_back(t);
  } else {
    xt = LinearTicks(x_lo, x_hi);
  }
  for (double t : xt) {
    const double x = sx(t);
    s += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(top + ph) + "\" x2=\"" + Num(x) + "\" y2=\"" +
         Num(top + ph + 4) + "\" stroke=\"#888888\"/><text x=\"" + Num(x) + "\" y=\"" +
         Num(top + ph + 16) + "\" font-size=\"11\" text-anchor=\"middle\">" + FormatSig(t, 3) +
         "</text>\n";
  }
  for (double t : LinearTicks(0, y_hi)) {
    const double y = sy(t);
    s += "<line x1=\"" + Num(left - 4) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(left) + "\" y2=\"" +
         Num(y) + "\" stroke=\"#888888\"/><text x=\"" + Num(left - 6) + "\" y=\"" + Num(y + 4) +
         "\" font-size=\"11\" text-anchor=\"end\">" + FormatSig(t, 3) + "</text>\n";
  }
  s += "<text x=\"" + Num(left + pw / 2) + "\" y=\"" + Num(H - 8) +
       "\" font-size=\"12\" text-anchor=\"middle\">" + HtmlEscape(plot.x_label) + "</text>\n";
  s += "<text x=\"14\" y=\"" + Num(top + ph / 2) + "\" font-size=\"12\" text-anchor=\"middle\" " +
       "transform=\"rotate(-90 14 " + Num(top + ph / 2) + ")\">" + HtmlEscape(plot.y_label) +
       "</text>\n";
  for (double r : plot.x_rules)
    if ((!plot.log_x || r > 0) && r >= x_lo && r <= x_hi)
      s += "<line x1=\"" + Num(sx(r)) + "\" y1=\"" + Num(top) + "\" x2=\"" + Num(sx(r)) +
           "\" y2=\"" + Num(top + ph) + "\" stroke=\"#444444\" stroke-dasharray=\"4 3\"/>\n";
  for (double r : plot.y_rules)
    if (r <= y_hi)
      s += "<line x1=\"" + Num(left) + "\" y1=\"" + Num(sy(r)) + "\" x2=\"" + Num(left + pw) +
           "\" y2=\"" + Num(sy(r)) + "\" stroke=\"#444444\" stroke-dasharray=\"4 3\"/>\n";
  // Points.
  for (const ScatterPoint* p : shown) {
    const bool clipped = p->y > y_hi;
    s += "<g>" + Marker(clipped ? "triangle" : p->shape, sx(p->x), sy(p->y), p->colour) +
         "<title>" + HtmlEscape(p->tooltip) + "</title></g>\n";
  }
  // Legend, top right inside the plot.
  double ly = top + 14;
  for (const ScatterLegend& l : plot.legend) {
    const double lx = left + pw - 130;
    s += Marker(l.shape, lx, ly - 4, l.colour) + "<text x=\"" + Num(lx + 10) + "\" y=\"" +
         Num(ly) + "\" font-size=\"11\">" + HtmlEscape(l.label) + "</text>\n";
    ly += 15;
  }
  s += "</svg>\n";
  return s;
}

}  // namespace graspscore
