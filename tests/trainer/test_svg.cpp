// The SVG writer (trainer/svg.hpp) and the run pictures (trainer/figures.hpp): round ticks that cover the
// data, labels with the decimals their step needs, escaped text, every text inside the picture.
#include <doctest/doctest.h>

#include <cmath>
#include <regex>
#include <string>

#include "trainer/figures.hpp"
#include "trainer/svg.hpp"

using namespace tdgr;

namespace {

double attribute(const std::string& svg, const char* name) {
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(svg, r, std::regex(std::string("<svg[^>]* ") + name + "=\"([0-9.]+)\""));
    return r;
  }();
  return m.empty() ? -1 : std::stod(m[1]);
}

// Every <text> starts inside the picture, and (by the writer's width estimate) ends inside it.
void texts_inside(const std::string& svg) {
  const double W = attribute(svg, "width"), H = attribute(svg, "height");
  REQUIRE(W > 0);
  const std::regex text(
      "<text x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" font-size=\"([0-9.]+)\" "
      "text-anchor=\"(\\w+)\"[^>]*>([^<]*)</text>");
  int n = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator();
       ++it, ++n) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]), size = std::stod((*it)[3]);
    const std::string anchor = (*it)[4];
    const std::string body = std::regex_replace(std::string((*it)[5]), std::regex("&[a-z]+;"), "x");
    const double w = svg::text_width(body, size);
    const double left = anchor == "start" ? x : anchor == "middle" ? x - w / 2 : x - w;
    CAPTURE(body);
    CHECK(left >= 0);
    CHECK(left + w <= W + 1e-6);
    CHECK(y > 0);
    CHECK(y <= H);
  }
  CHECK(n > 0);
}

RunMetrics two_stage_run() {
  RunMetrics m;
  m.benchmark = "cw10";
  m.method = "tdgr";
  m.preset = "smoke";
  m.seed = 3;
  m.episodes_per_task = 10;
  m.tasks = {"hammer", "push-wall", "handle-press-side"};
  m.stages = {"hammer", "push-wall", "handle-press-side"};
  m.success_matrix = {{0.9, 0.0, 0.1}, {0.5, 1.0, 0.0}};
  m.generator_loss_matrix = SuccessMatrix{{0.0123, NAN, NAN}, {0.0150, 0.0041, NAN}};
  m.per_stage_peak_rss_bytes = {100 << 20, 110 << 20};
  return m;
}

}  // namespace

TEST_CASE("svg: ticks are round values covering the range, labelled with the decimals of their step") {
  const std::vector<double> t = svg::nice_ticks(0.0041, 0.0169, 5);
  REQUIRE(t.size() >= 3);
  CHECK(t.front() <= 0.0041);
  CHECK(t.back() >= 0.0169);
  const double step = t[1] - t[0];
  CHECK(step == doctest::Approx(0.005));
  for (double v : t) CHECK(std::abs(v / step - std::round(v / step)) < 1e-9);
  CHECK(svg::tick_label(0.004, 0.002) == "0.004");
  CHECK(svg::tick_label(20, 20) == "20");
  CHECK(svg::tick_label(0.15, 0.05) == "0.15");
  const std::vector<double> pct = svg::nice_ticks(0, 100, 5);
  CHECK(pct == std::vector<double>{0, 20, 40, 60, 80, 100});
}

TEST_CASE("svg: text is escaped, and a chart keeps its legend and notes inside the picture") {
  svg::LineChart c;
  c.title = "a <b> & 'c'";
  svg::Series long_label;
  long_label.label = "a very long series label that must not be cut off at the right";
  long_label.points = {{1, 2}, {2, 3}};
  c.series.push_back(long_label);
  c.notes.push_back("a note");
  const std::string out = svg::render(c);
  CHECK(out.find("a &lt;b&gt; &amp; &apos;c&apos;") != std::string::npos);
  CHECK(out.rfind("</svg>\n") == out.size() - 7);
  texts_inside(out);
}

TEST_CASE("figures: the heatmap, per-task success, figure 4 and the memory curve of a run") {
  const RunMetrics m = two_stage_run();
  const std::string heat = success_heatmap_svg(m);
  CHECK(heat.find(">90</text>") != std::string::npos);   // hammer after stage 1
  CHECK(heat.find(">100</text>") != std::string::npos);  // push-wall after stage 2
  texts_inside(heat);
  texts_inside(task_success_svg(m));
  const std::string loss = generator_loss_svg(m);
  CHECK(loss.find("0.0041") == std::string::npos);  // no raw data values as tick labels
  texts_inside(loss);
  const std::string mem = stage_memory_svg({m}, {"t-DGR"});
  CHECK(mem.find("t-DGR: stage 2 110.0 MiB, stage 2 110.0 MiB (+0.0 %)") != std::string::npos);
  texts_inside(mem);
  RunMetrics none = m;
  none.generator_loss_matrix.reset();
  CHECK(generator_loss_svg(none).empty());
}
