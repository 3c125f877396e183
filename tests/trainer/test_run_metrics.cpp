// metrics.json as RunMetrics: what is written reads back the same, files from older runs still read,
// and a damaged field is named.
#include <cmath>
#include <limits>

#include "doctest/doctest.h"
#include "tdgr/task_registry.hpp"
#include "trainer/run_metrics.hpp"

using namespace tdgr;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunMetrics two_stage_run() {
  RunMetrics m;
  m.benchmark = "cw10";
  m.method = "tdgr";
  m.generator = "diffusion";
  m.preset = "smoke";
  m.seed = 18446744073709551615ull;  // above INT64_MAX: stays exact
  for (int i = 0; i < kNumTasks; ++i) m.tasks.push_back(task_entry(i).info.name);
  m.stages = {"hammer", "push-wall"};
  m.episodes_per_task = 3;
  m.success_matrix = {{1.0, kNaN, 0, 0, 0, 0, 0, 0, 0, 0}, {0.5, 1.0 / 3, 0, 0, 0, 0, 0, 0, 0, 0}};
  std::vector<Stage> stages(2);
  stages[0].own_task = 0;
  stages[1].own_task = 1;
  m.summary = compute_metrics(stages, m.success_matrix, {}, false);
  m.generator_loss_matrix = SuccessMatrix{{0.25, kNaN}, {0.125, 0.0625}};
  TaskFidelity f;
  f.task = 1;
  f.windows = 40;
  f.spread_ratio = 0.8;
  f.coverage = 0.03;
  f.coverage_floor = 0.02;
  f.precision = kNaN;
  m.replay_fidelity = std::vector<StageFidelity>{{}, {f}};
  m.timing = {1.5, 2.0, 3.25, 0.5, 6.0};
  m.per_stage_peak_rss_bytes = {1 << 20, 3 << 20};
  m.binary.set("commit", "abc123");
  return m;
}

}  // namespace

TEST_CASE("run metrics: written, parsed and written again gives the same text") {
  const RunMetrics m = two_stage_run();
  const std::string text = json::dump(to_json(m));
  const RunMetrics back = run_metrics_from_json(json::parse(text, "metrics.json"));
  CHECK(json::dump(to_json(back)) == text);
  CHECK(back.seed == m.seed);
  CHECK(back.stages_done() == 2);
  CHECK(back.peak_rss_bytes() == 3 << 20);
  CHECK(std::isnan(back.success_matrix[0][1]));
  CHECK(back.summary.forgetting == doctest::Approx(0.5 * ((1.0 - 0.5) + 0.0)));
  REQUIRE(back.replay_fidelity);
  CHECK(back.replay_fidelity->at(0).empty());  // a stage that measured nothing: {} on disk, not null
  CHECK(back.replay_fidelity->at(1).at(0).task == 1);
  CHECK(std::isnan(back.replay_fidelity->at(1).at(0).precision));
}

TEST_CASE("run metrics: absent optional parts read as absent, null ones too") {
  RunMetrics m = two_stage_run();
  m.generator.clear();
  m.generator_loss_matrix.reset();
  m.replay_fidelity.reset();
  json::Value v = to_json(m);
  CHECK(v.at("generator").is_null());
  CHECK(v.at("generator_loss_matrix").is_null());
  CHECK(v.at("replay_fidelity").is_null());
  const RunMetrics back = run_metrics_from_json(v);
  CHECK(back.generator.empty());
  CHECK(!back.generator_loss_matrix);
  CHECK(!back.replay_fidelity);
  // a run from before these keys existed
  json::Value old;
  for (const auto& [key, value] : v.as_object())
    if (key != "replay_fidelity" && key != "binary" && key != "per_stage_peak_rss_bytes" &&
        key != "per_stage_learning_peak_rss_bytes" && key != "per_stage_start_rss_bytes" &&
        key != "reference_run")
      old.set(key, value);
  const RunMetrics from_old = run_metrics_from_json(old);
  CHECK(from_old.peak_rss_bytes() == 3 << 20);
  CHECK(from_old.per_stage_learning_peak_rss_bytes.empty());
  CHECK(from_old.per_stage_start_rss_bytes.empty());
  CHECK(from_old.binary.is_null());
}

TEST_CASE("run metrics: a damaged field is named with its file and key") {
  std::string text = json::dump(to_json(two_stage_run()));
  const std::string from = "\"total\": 6.0", to = "\"total\": \"six\"";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), to);
  CHECK_THROWS_WITH(run_metrics_from_json(json::parse(text, "run/metrics.json")),
                    doctest::Contains("run/metrics.json: key \"timing_s.total\""));
}
