#include "trainer/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tdgr::svg {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string attr(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + value + "\"";
}

}  // namespace

Document::Document(double width, double height) : width_(width), height_(height) {
  rect(0, 0, width, height, "white");
}

void Document::rect(double x, double y, double w, double h, const std::string& fill,
                    const std::string& stroke) {
  body_ += "<rect" + attr("x", num(x)) + attr("y", num(y)) + attr("width", num(w)) + attr("height", num(h)) +
           attr("fill", fill) + attr("stroke", stroke) + "/>\n";
}

void Document::line(double x1, double y1, double x2, double y2, const std::string& stroke, double width,
                    const std::string& dash) {
  body_ += "<line" + attr("x1", num(x1)) + attr("y1", num(y1)) + attr("x2", num(x2)) + attr("y2", num(y2)) +
           attr("stroke", stroke) + attr("stroke-width", num(width)) +
           (dash.empty() ? "" : attr("stroke-dasharray", dash)) + "/>\n";
}

void Document::polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke,
                        double width, const std::string& dash, double opacity) {
  if (points.empty()) return;
  std::string pts;
  for (const auto& [x, y] : points) pts += num(x) + "," + num(y) + " ";
  pts.pop_back();
  body_ += "<polyline fill=\"none\"" + attr("stroke", stroke) + attr("stroke-width", num(width)) +
           (dash.empty() ? "" : attr("stroke-dasharray", dash)) +
           (opacity < 1 ? attr("stroke-opacity", num(opacity)) : "") + attr("points", pts) + "/>\n";
}

void Document::circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke,
                      double stroke_width, const std::string& dash, double opacity) {
  body_ += "<circle" + attr("cx", num(cx)) + attr("cy", num(cy)) + attr("r", num(r)) + attr("fill", fill) +
           attr("stroke", stroke) + (stroke == "none" ? "" : attr("stroke-width", num(stroke_width))) +
           (dash.empty() ? "" : attr("stroke-dasharray", dash)) +
           (opacity < 1 ? attr("fill-opacity", num(opacity)) : "") + "/>\n";
}

void Document::text(double x, double y, const std::string& text, const TextStyle& st) {
  body_ += "<text" + attr("x", num(x)) + attr("y", num(y)) + attr("font-size", num(st.size)) +
           attr("text-anchor", st.anchor) + attr("fill", st.fill) +
           (st.bold ? attr("font-weight", "bold") : "") + ">" + escaped(text) + "</text>\n";
}

std::string Document::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\"" + attr("width", num(width_)) +
         attr("height", num(height_)) + attr("viewBox", "0 0 " + num(width_) + " " + num(height_)) +
         " font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n" + body_ + "</svg>\n";
}

double text_width(const std::string& text, double size) {
  return 0.6 * size * static_cast<double>(text.size());
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  // whole multiples of the step, from the one at or below lo to the one at or above hi
  const long first = static_cast<long>(std::floor(lo / step + 1e-9)),
             last = static_cast<long>(std::ceil(hi / step - 1e-9));
  std::vector<double> ticks;
  for (long k = first; k <= last; ++k) ticks.push_back(static_cast<double>(k) * step);
  return ticks;
}

std::string tick_label(double value, double step) {
  int decimals = 0;
  while (decimals < 8 &&
         std::abs(step * std::pow(10.0, decimals) - std::round(step * std::pow(10.0, decimals))) > 1e-6)
    ++decimals;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

const char* colour(int i) {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[((i % 10) + 10) % 10];
}

const char* line_dash(int i) { return i >= 10 ? "6,3" : ""; }

std::string render(const LineChart& c, double plot_width, double plot_height) {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const Series& s : c.series)
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
    }
  for (const auto& [x, _] : c.x_ticks) xlo = std::min(xlo, x), xhi = std::max(xhi, x);
  if (!std::isfinite(xlo)) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  if (c.y_min) ylo = *c.y_min;
  if (c.y_max) yhi = *c.y_max;
  if (!(yhi > ylo)) yhi = ylo + 1;
  std::vector<double> yt = nice_ticks(ylo, yhi, 5);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  if (!c.y_min) ylo = yt.front();
  if (!c.y_max) yhi = yt.back();
  if (!(xhi > xlo)) xhi = xlo + 1;
  std::vector<std::pair<double, std::string>> xt = c.x_ticks;
  if (xt.empty()) {
    const std::vector<double> v = nice_ticks(xlo, xhi, 6);
    const double xstep = v.size() > 1 ? v[1] - v[0] : 1;
    xlo = v.front(), xhi = v.back();
    for (double x : v) xt.push_back({x, tick_label(x, xstep)});
  }

  // Layout: y labels at the left, legend column at the right, notes below.
  double ylabel_w = 0;
  for (double v : yt) ylabel_w = std::max(ylabel_w, text_width(tick_label(v, ystep), 11));
  double legend_w = 0;
  for (const Series& s : c.series) legend_w = std::max(legend_w, 26 + text_width(s.label, 11));
  const double L = 24 + ylabel_w, T = c.title.empty() ? 30 : 48, legend_gap = c.series.empty() ? 0 : 24;
  const double notes_h = 18.0 * static_cast<double>(c.notes.size());
  double W = L + plot_width + legend_gap + legend_w + 16;
  for (const std::string& n : c.notes) W = std::max(W, 16 + text_width(n, 10.5) + 16);
  W = std::max(W, 16 + text_width(c.title, 14) + 16);
  const double legend_h = 18.0 * static_cast<double>(c.series.size());
  const double H = T + std::max(plot_height, legend_h) + 44 + notes_h + 8;
  auto X = [&](double x) { return L + plot_width * (x - xlo) / (xhi - xlo); };
  auto Y = [&](double y) { return T + plot_height * (yhi - y) / (yhi - ylo); };

  Document d(W, H);
  if (!c.title.empty()) d.text(16, 24, c.title, {14, "start", "#111", true});
  d.text(L - 8, T - 10, c.y_label, {11, "start", "#444"});
  for (double v : yt) {
    if (v < ylo - 1e-12 || v > yhi + 1e-12) continue;
    d.line(L, Y(v), L + plot_width, Y(v), "#e3e3e3");
    d.text(L - 6, Y(v) + 4, tick_label(v, ystep), {11, "end", "#333"});
  }
  for (const auto& [x, label] : xt) {
    d.line(X(x), T + plot_height, X(x), T + plot_height + 4, "#333");
    d.text(X(x), T + plot_height + 17, label, {11, "middle", "#333"});
  }
  d.line(L, T + plot_height, L + plot_width, T + plot_height, "#333");
  d.line(L, T, L, T + plot_height, "#333");
  d.text(L + plot_width / 2, T + plot_height + 36, c.x_label, {11, "middle", "#444"});
  for (const Series& s : c.series) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& [x, y] : s.points)
      if (std::isfinite(x) && std::isfinite(y)) pts.push_back({X(x), Y(std::clamp(y, ylo, yhi))});
    d.polyline(pts, s.colour, 2, s.dash);
    if (s.markers)
      for (const auto& [x, y] : pts) d.circle(x, y, 2.8, s.colour);
  }
  const double lx = L + plot_width + legend_gap;
  for (size_t i = 0; i < c.series.size(); ++i) {
    const double ly = T + 6 + 18.0 * static_cast<double>(i);
    d.line(lx, ly, lx + 18, ly, c.series[i].colour, 2.5, c.series[i].dash);
    d.text(lx + 24, ly + 4, c.series[i].label, {11});
  }
  for (size_t i = 0; i < c.notes.size(); ++i)
    d.text(16, T + std::max(plot_height, legend_h) + 60 + 18.0 * static_cast<double>(i), c.notes[i],
           {10.5, "start", "#555"});
  return d.str();
}

}  // namespace tdgr::svg
