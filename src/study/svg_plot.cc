#include "study/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace mdvae {
namespace {

// Colour-blind-safe palette (Okabe & Ito 2008), cycled by group in first-seen order.
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string TickText(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string SvgDocument(const std::string& svg_element) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg_element;
}

std::vector<double> LinearTicks(double lo, double hi, int count) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

std::string ScatterPlotSvg(const std::vector<PlotPoint>& all, const PlotOptions& o, const std::vector<size_t>& front) {
  // Points kept (finite, and x > 0 on a log axis), with their original index for the front.
  std::vector<size_t> kept;
  for (size_t i = 0; i < all.size(); ++i) {
    const PlotPoint& p = all[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && (!o.log_x || p.x > 0)) kept.push_back(i);
  }
  const double left = 70, right = 170, top = 40, bottom = 55;  // margins; the legend sits right
  const double pw = o.width - left - right, ph = o.height - top - bottom;
  auto fx = [&](double x) { return o.log_x ? std::log10(x) : x; };
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!kept.empty()) {
    x0 = x1 = fx(all[kept[0]].x);
    y0 = y1 = all[kept[0]].y;
    for (size_t i : kept) {
      x0 = std::min(x0, fx(all[i].x)), x1 = std::max(x1, fx(all[i].x));
      y0 = std::min(y0, all[i].y), y1 = std::max(y1, all[i].y);
    }
  }
  // Axis ranges: log axes span whole decades; linear ones get 8% padding (or a unit if flat).
  if (o.log_x) {
    x0 = std::floor(x0), x1 = std::max(x0 + 1, std::ceil(x1));
  } else {
    const double pad = x1 > x0 ? 0.08 * (x1 - x0) : 1.0;
    x0 -= pad, x1 += pad;
  }
  {
    const double pad = y1 > y0 ? 0.08 * (y1 - y0) : 1.0;
    y0 -= pad, y1 += pad;
  }
  auto sx = [&](double x) { return left + (fx(x) - x0) / (x1 - x0) * pw; };
  auto sy = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };

  std::map<std::string, std::string> colour;
  std::vector<std::string> groups;
  for (size_t i : kept) {
    if (colour.count(all[i].group)) continue;
    colour[all[i].group] = kPalette[groups.size() % (sizeof(kPalette) / sizeof(kPalette[0]))];
    groups.push_back(all[i].group);
  }

  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << o.width << "\" height=\"" << o.height
    << "\" viewBox=\"0 0 " << o.width << " " << o.height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << o.width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << XmlEscape(o.title)
    << "</text>\n";
  // Axes, grid and ticks.
  s << "<g stroke=\"#999\" stroke-width=\"1\">\n"
    << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\"" << top + ph << "\"/>\n"
    << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph << "\"/>\n"
    << "</g>\n<g fill=\"#333\">\n";
  std::vector<double> xticks;
  if (o.log_x) {
    for (double d = x0; d <= x1 + 1e-9; d += 1) xticks.push_back(std::pow(10.0, d));
  } else {
    xticks = LinearTicks(x0, x1);
  }
  for (double t : xticks) {
    const double px = sx(t);
    s << "<line x1=\"" << Num(px) << "\" y1=\"" << top << "\" x2=\"" << Num(px) << "\" y2=\"" << top + ph + 4
      << "\" stroke=\"#e5e5e5\"/>\n<text x=\"" << Num(px) << "\" y=\"" << top + ph + 18
      << "\" text-anchor=\"middle\">" << TickText(t) << "</text>\n";
  }
  for (double t : LinearTicks(y0, y1)) {
    const double py = sy(t);
    s << "<line x1=\"" << left - 4 << "\" y1=\"" << Num(py) << "\" x2=\"" << left + pw << "\" y2=\"" << Num(py)
      << "\" stroke=\"#e5e5e5\"/>\n<text x=\"" << left - 8 << "\" y=\"" << Num(py + 4) << "\" text-anchor=\"end\">"
      << TickText(t) << "</text>\n";
  }
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << o.height - 12 << "\" text-anchor=\"middle\">"
    << XmlEscape(o.x_label) << (o.log_x ? " (log scale)" : "") << "</text>\n"
    << "<text transform=\"translate(18," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << XmlEscape(o.y_label) << "</text>\n</g>\n";
  // The front: a staircase (each point's error holds until the next, cheaper-to-worse step).
  std::vector<size_t> shown_front;
  for (size_t i : front) {
    if (std::find(kept.begin(), kept.end(), i) != kept.end()) shown_front.push_back(i);
  }
  if (shown_front.size() > 1) {
    s << "<polyline fill=\"none\" stroke=\"#444\" stroke-dasharray=\"5,4\" points=\"";
    for (size_t k = 0; k < shown_front.size(); ++k) {
      const PlotPoint& p = all[shown_front[k]];
      if (k > 0) s << Num(sx(p.x)) << "," << Num(sy(all[shown_front[k - 1]].y)) << " ";
      s << Num(sx(p.x)) << "," << Num(sy(p.y)) << " ";
    }
    s << "\"/>\n";
  }
  for (size_t i : shown_front) {
    s << "<circle cx=\"" << Num(sx(all[i].x)) << "\" cy=\"" << Num(sy(all[i].y))
      << "\" r=\"8\" fill=\"none\" stroke=\"#444\" stroke-width=\"1.5\" class=\"front\"/>\n";
  }
  for (size_t i : kept) {
    const PlotPoint& p = all[i];
    s << "<circle cx=\"" << Num(sx(p.x)) << "\" cy=\"" << Num(sy(p.y)) << "\" r=\"4\" fill=\"" << colour[p.group]
      << "\"><title>" << XmlEscape(p.label) << ": " << Num(p.x) << ", " << Num(p.y) << "</title></circle>\n"
      << "<text x=\"" << Num(sx(p.x) + 7) << "\" y=\"" << Num(sy(p.y) - 6) << "\" font-size=\"10\">"
      << XmlEscape(p.label) << "</text>\n";
  }
  // Legend.
  double ly = top + 10;
  for (const std::string& g : groups) {
    s << "<circle cx=\"" << left + pw + 20 << "\" cy=\"" << ly << "\" r=\"4\" fill=\"" << colour[g] << "\"/>\n"
      << "<text x=\"" << left + pw + 30 << "\" y=\"" << ly + 4 << "\">" << XmlEscape(g) << "</text>\n";
    ly += 18;
  }
  if (!shown_front.empty()) {
    s << "<circle cx=\"" << left + pw + 20 << "\" cy=\"" << ly << "\" r=\"8\" fill=\"none\" stroke=\"#444\"/>\n"
      << "<text x=\"" << left + pw + 32 << "\" y=\"" << ly + 4 << "\">Pareto front</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace mdvae
