#include "trainer/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace tdgr {

namespace {
// Ten distinguishable colours (the task lines, in one-hot order).
const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}
}  // namespace

std::string generator_loss_svg(const RunMetrics& m) {
  if (!m.generator_loss_matrix || m.generator_loss_matrix->empty()) return "";
  const SuccessMatrix& rows = *m.generator_loss_matrix;
  const std::vector<std::string>& tasks = m.tasks;
  const std::vector<std::string>& stage_names = m.stages;
  const int S = static_cast<int>(stage_names.size()), done = static_cast<int>(rows.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const std::vector<double>& r : rows)
    for (double x : r)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(hi >= lo)) return "";
  const double pad = std::max(1e-3, 0.08 * (hi - lo));
  lo -= pad;
  hi += pad;
  const double W = 760, H = 460, L = 70, R = 170, T = 40, B = 110;
  auto X = [&](int s) { return L + (S > 1 ? (W - L - R) * s / (S - 1) : 0.0); };
  auto Y = [&](double v) { return T + (H - T - B) * (hi - v) / (hi - lo); };
  std::string svg =
      fmt("<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif' "
          "font-size='12'>\n",
          W, H);
  svg += "<rect width='100%' height='100%' fill='white'/>\n";
  svg += "<text x='" + fmt("%.0f", L) +
         "' y='16' font-size='15'>Generator loss on each task's real data after each stage (" + m.benchmark +
         " " + m.method + ", seed " + std::to_string(m.seed) + ")</text>\n";
  svg += fmt("<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='black'/>\n", L, H - B, W - R, H - B);
  svg += fmt("<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='black'/>\n", L, T, L, H - B);
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    svg += fmt("<text x='%.1f' y='%.1f' text-anchor='end'>%.4g</text>\n", L - 6, Y(v) + 4, v);
    svg += fmt("<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", L, Y(v), W - R, Y(v));
  }
  for (int s = 0; s < S; ++s)
    svg += fmt("<text x='%.1f' y='%.1f' text-anchor='middle'>%.0f</text>\n", X(s), H - B + 16, s + 1.0);
  // Stage names below the axis, in rows (no rotated text: not every SVG renderer draws it).
  std::vector<std::string> lines{"stages:"};
  for (int s = 0; s < S; ++s) {
    const std::string item = " " + std::to_string(s + 1) + " " + stage_names[s] + (s + 1 < S ? "," : "");
    if (lines.back().size() + item.size() > 90) lines.emplace_back("       ");
    lines.back() += item;
  }
  for (size_t i = 0; i < lines.size(); ++i)
    svg += fmt("<text x='%.1f' y='%.1f' font-size='11'>", L, H - B + 40 + 14.0 * i) + lines[i] + "</text>\n";
  svg += fmt("<text x='%.1f' y='%.1f'>diffusion loss</text>\n", 8, T - 8);
  for (size_t t = 0; t < tasks.size() && t < 10; ++t) {
    std::string pts, marks;
    int n = 0;
    for (int s = 0; s < done; ++s) {
      if (t >= rows[s].size() || !std::isfinite(rows[s][t])) continue;
      const double x = rows[s][t];
      pts += fmt("%.1f,%.1f ", X(s), Y(x));
      marks += fmt("<circle cx='%.1f' cy='%.1f' r='3' fill='", X(s), Y(x)) + kColours[t] + "'/>\n";
      ++n;
    }
    if (n == 0) continue;
    svg += std::string("<polyline fill='none' stroke-width='2' stroke='") + kColours[t] + "' points='" + pts +
           "'/>\n" + marks;
    svg += fmt("<rect x='%.1f' y='%.1f' width='12' height='3' fill='", W - R + 14, T + 18 * t + 6) +
           kColours[t] + "'/>" + fmt("<text x='%.1f' y='%.1f'>", W - R + 32, T + 18 * t + 12) + tasks[t] +
           "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace tdgr
