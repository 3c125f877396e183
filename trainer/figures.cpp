#include "trainer/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "trainer/svg.hpp"

namespace tdgr {

namespace {

std::string run_title(const RunMetrics& m) {
  return m.benchmark + " " + m.method + ", seed " + std::to_string(m.seed) + ", preset " + m.preset;
}

// Stage numbers as x ticks, and the stage names as wrapped note lines ("stages: 1 hammer, 2 push-wall, ...").
void stage_axis(const RunMetrics& m, svg::LineChart& c) {
  const int S = static_cast<int>(m.stages.size());
  const int every = S > 12 ? 2 : 1;  // CW20: every other number, so the labels never touch
  for (int s = 0; s < S; ++s)
    if (s % every == 0 || s + 1 == S) c.x_ticks.push_back({s + 1.0, std::to_string(s + 1)});
  std::string line = "stages:";
  for (int s = 0; s < S; ++s) {
    const std::string item = " " + std::to_string(s + 1) + " " + m.stages[s] + (s + 1 < S ? "," : "");
    if (line.size() + item.size() > 100) c.notes.push_back(line), line = "       ";
    line += item;
  }
  c.notes.push_back(line);
}

std::string percent(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f", 100 * v);
  return buf;
}

}  // namespace

std::string generator_loss_svg(const RunMetrics& m) {
  if (!m.generator_loss_matrix || m.generator_loss_matrix->empty()) return "";
  const SuccessMatrix& rows = *m.generator_loss_matrix;
  svg::LineChart c;
  c.title = "Generator loss on each task's real data after each stage (" + run_title(m) + ")";
  c.x_label = "stage";
  c.y_label = "diffusion loss";
  stage_axis(m, c);
  bool any = false;
  for (size_t t = 0; t < m.tasks.size(); ++t) {
    svg::Series s{m.tasks[t], {}, svg::colour(static_cast<int>(t)), svg::line_dash(static_cast<int>(t))};
    for (size_t st = 0; st < rows.size(); ++st)
      if (t < rows[st].size() && std::isfinite(rows[st][t])) s.points.push_back({st + 1.0, rows[st][t]});
    any = any || !s.points.empty();
    c.series.push_back(std::move(s));
  }
  return any ? svg::render(c) : "";
}

std::string task_success_svg(const RunMetrics& m) {
  if (m.success_matrix.empty()) return "";
  svg::LineChart c;
  c.title = "Success of each task after each stage (" + run_title(m) + ")";
  c.x_label = "stage";
  c.y_label = "success %";
  c.y_min = 0;
  c.y_max = 100;
  stage_axis(m, c);
  c.notes.push_back(std::to_string(m.episodes_per_task) + " evaluation episodes a task after every stage");
  for (size_t t = 0; t < m.tasks.size(); ++t) {
    svg::Series s{m.tasks[t], {}, svg::colour(static_cast<int>(t)), svg::line_dash(static_cast<int>(t))};
    for (size_t st = 0; st < m.success_matrix.size(); ++st)
      if (t < m.success_matrix[st].size() && std::isfinite(m.success_matrix[st][t]))
        s.points.push_back({st + 1.0, 100 * m.success_matrix[st][t]});
    c.series.push_back(std::move(s));
  }
  return svg::render(c);
}

std::string success_heatmap_svg(const RunMetrics& m) {
  if (m.success_matrix.empty()) return "";
  const int S = static_cast<int>(m.stages.size()), done = static_cast<int>(m.success_matrix.size());
  const int K = static_cast<int>(m.tasks.size());
  double name_w = 0;
  for (const std::string& t : m.tasks) name_w = std::max(name_w, svg::text_width(t, 12));
  const double cell_w = S > 12 ? 34 : 46, cell_h = 26, L = 24 + name_w, T = 70;
  const double grid_w = cell_w * S, grid_h = cell_h * K;
  std::vector<std::string> notes{
      "cell: the task's success (%) after the stage, " + std::to_string(m.episodes_per_task) +
      " episodes; outlined: the task's own stage; blank: not evaluated or not yet run"};
  std::string line = "stages:";
  for (int s = 0; s < S; ++s) {
    const std::string item = " " + std::to_string(s + 1) + " " + m.stages[s] + (s + 1 < S ? "," : "");
    if (line.size() + item.size() > 100) notes.push_back(line), line = "       ";
    line += item;
  }
  notes.push_back(line);
  double W = L + grid_w + 24 + 70;
  for (const std::string& n : notes) W = std::max(W, 16 + svg::text_width(n, 10.5) + 16);
  const std::string title = "Success matrix (" + run_title(m) + ")";
  W = std::max(W, 16 + svg::text_width(title, 14) + 16);
  const double H = T + grid_h + 24 + 18.0 * static_cast<double>(notes.size()) + 10;
  svg::Document d(W, H);
  d.text(16, 24, title, {14, "start", "#111", true});
  d.text(L + grid_w / 2, T - 30, "stage", {11, "middle", "#444"});
  // white (0 %) to dark green (100 %); text turns white on the dark half
  auto fill = [](double v) {
    const double a = std::clamp(v, 0.0, 1.0);
    char buf[16];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(247 - a * (247 - 0)),
                  static_cast<int>(252 - a * (252 - 104)), static_cast<int>(245 - a * (245 - 55)));
    return std::string(buf);
  };
  for (int s = 0; s < S; ++s)
    d.text(L + cell_w * (s + 0.5), T - 10, std::to_string(s + 1), {11, "middle", "#333"});
  for (int k = 0; k < K; ++k) {
    const double y = T + cell_h * k;
    d.text(L - 8, y + cell_h / 2 + 4, m.tasks[k], {12, "end", "#222"});
    for (int s = 0; s < S; ++s) {
      const double x = L + cell_w * s;
      const double v =
          s < done && k < static_cast<int>(m.success_matrix[s].size()) ? m.success_matrix[s][k] : NAN;
      d.rect(x, y, cell_w, cell_h, std::isfinite(v) ? fill(v) : "#ffffff", "#e0e0e0");
      if (std::isfinite(v))
        d.text(x + cell_w / 2, y + cell_h / 2 + 4, percent(v), {11, "middle", v > 0.55 ? "#ffffff" : "#222"});
    }
  }
  // each task's own stage(s), outlined
  for (int s = 0; s < S; ++s) {
    const std::string& name = m.stages[s];
    for (int k = 0; k < K; ++k)
      if (m.tasks[k] == name) {
        const double x = L + cell_w * s, y = T + cell_h * k;
        d.line(x, y, x + cell_w, y, "#222", 1.5);
        d.line(x, y + cell_h, x + cell_w, y + cell_h, "#222", 1.5);
        d.line(x, y, x, y + cell_h, "#222", 1.5);
        d.line(x + cell_w, y, x + cell_w, y + cell_h, "#222", 1.5);
      }
  }
  // colour scale
  const double sx = L + grid_w + 24;
  for (int i = 0; i <= 10; ++i)
    d.rect(sx, T + grid_h - (i + 1) * grid_h / 11, 16, grid_h / 11, fill(i / 10.0));
  d.text(sx + 22, T + 10, "100 %", {10.5, "start", "#333"});
  d.text(sx + 22, T + grid_h, "0 %", {10.5, "start", "#333"});
  for (size_t i = 0; i < notes.size(); ++i)
    d.text(16, T + grid_h + 28 + 18.0 * static_cast<double>(i), notes[i], {10.5, "start", "#555"});
  return d.str();
}

std::string stage_memory_svg(const std::vector<RunMetrics>& runs, const std::vector<std::string>& labels) {
  svg::LineChart c;
  c.title = "Peak resident memory of the trainer in each stage";
  c.x_label = "stage";
  c.y_label = "peak RSS (MiB)";
  c.y_min = 0;
  size_t stages = 0;
  // A run's curve: a stage's peak, or (dashed) its learning's alone.
  auto add = [&](const std::vector<long long>& rss, const std::string& label, int colour, bool dashed) {
    if (rss.empty()) return;
    svg::Series s{label, {}, svg::colour(colour), dashed ? "6,3" : ""};
    for (size_t st = 0; st < rss.size(); ++st)
      s.points.push_back({st + 1.0, static_cast<double>(rss[st]) / (1 << 20)});
    stages = std::max(stages, rss.size());
    char note[240];
    std::snprintf(note, sizeof note, "%s: stage %zu %.1f MiB, stage 2 %.1f MiB (%+.1f %%)", label.c_str(),
                  rss.size(), rss.back() / 1048576.0, rss.size() > 1 ? rss[1] / 1048576.0 : NAN,
                  rss.size() > 1 ? 100.0 * (static_cast<double>(rss.back()) / rss[1] - 1) : NAN);
    c.notes.push_back(note);
    c.series.push_back(std::move(s));
  };
  for (size_t i = 0; i < runs.size(); ++i) {
    add(runs[i].per_stage_peak_rss_bytes, labels[i], static_cast<int>(i), false);
    add(runs[i].per_stage_learning_peak_rss_bytes, labels[i] + ", learning only", static_cast<int>(i), true);
  }
  if (c.series.empty()) return "";
  for (size_t s = 0; s < stages; ++s)
    if (stages <= 12 || s % 2 == 0 || s + 1 == stages) c.x_ticks.push_back({s + 1.0, std::to_string(s + 1)});
  c.notes.push_back(
      "solid: the whole stage; dashed: its learning (replay, learner, generator) before the evaluation");
  c.notes.push_back(
      "and replay measures; the high-water mark is reset at each part's start (/proc/self/clear_refs),");
  c.notes.push_back("so a peak includes what earlier stages left allocated");
  return svg::render(c);
}

}  // namespace tdgr
