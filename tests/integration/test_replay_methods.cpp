// Smoke runs of every method through the protocol: the shape and consistency of metrics.json and of the
// replay records in progress.jsonl (not the success values), CW20 and BB10 replay, and a resumed t-DGR
// run that matches an uninterrupted one (generator, EMA and optimiser state included).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "tdgr/task.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/collect.hpp"
#include "trainer/json.hpp"
#include "trainer/run.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {
// Each test case has its own folder (CTest runs the cases as parallel processes): TMP/replay-methods/CASE,
// emptied, with its own small dataset.
std::string g_case_dir;
void begin_case(const std::string& name) {
  g_case_dir = std::string(TDGR_TEST_TMP) + "/replay-methods/" + name;
  fs::remove_all(g_case_dir);
  fs::create_directories(g_case_dir);
  CollectOptions co;
  co.per_task = 2;
  save_dataset(g_case_dir + "/demos.tdgrd", collect_demonstrations(co, nullptr));
}
std::string demos() { return g_case_dir + "/demos.tdgrd"; }

RunConfig smoke(const std::string& method, Benchmark benchmark = Benchmark::CW10) {
  RunConfig c = preset_config("smoke");
  c.method = method;
  c.benchmark = benchmark;
  c.data.path = demos();
  c.learner.hidden = {32, 32};
  c.eval.episodes = 1;
  c.eval.max_steps = 40;
  c.replay.gen_steps = 8;
  c.replay.gen_warmup_steps = 4;
  return c;
}

std::string out_dir(const std::string& name) {
  const std::string d = g_case_dir + "/" + name;
  fs::remove_all(d);
  return d;
}

std::vector<json::Value> records(const std::string& dir, const std::string& phase) {
  std::ifstream f(dir + "/progress.jsonl");
  std::vector<json::Value> out;
  std::string line;
  while (std::getline(f, line)) {
    json::Value v = json::parse(line, "progress.jsonl");
    if (v.at("phase").as_string() == phase) out.push_back(v);
  }
  return out;
}

void check_shape(const json::Value& m, const RunConfig& cfg, int stages) {
  CHECK(m.at("complete").as_bool());
  CHECK(m.at("method").as_string() == cfg.method);
  CHECK(m.at("stages").size() == static_cast<size_t>(stages));
  const auto& rows = m.at("success_matrix").as_array();
  REQUIRE(rows.size() == static_cast<size_t>(stages));
  for (const json::Value& r : rows) {
    REQUIRE(r.size() == static_cast<size_t>(kNumTasks));
    for (const json::Value& x : r.as_array()) CHECK((x.as_double() >= 0 && x.as_double() <= 1));
  }
  double last = 0;
  for (const json::Value& x : rows.back().as_array()) last += x.as_double() / kNumTasks;
  CHECK(m.at("average_success").as_double() == doctest::Approx(last));
  const json::Value& t = m.at("timing_s");
  for (const char* k : {"replay", "learner", "generator", "eval", "total"}) CHECK(t.at(k).as_double() >= 0);
  CHECK(m.at("peak_rss_bytes").as_int() > 0);
  // Every stage's resting memory, a stage's learning peak above it. Linux keeps RSS in per-CPU counters
  // read approximately (a batch of 32+ pages a CPU may be unflushed; CI saw a peak one page under the
  // resting figure it was reset to), so "above" allows a slack of 4 MiB: far less than any real stage.
  const long long counter_slack = 4ll << 20;
  const json::Array& rest = m.at("per_stage_start_rss_bytes").as_array();
  const json::Array& learning = m.at("per_stage_learning_peak_rss_bytes").as_array();
  REQUIRE(rest.size() == rows.size());
  REQUIRE(learning.size() == rows.size());
  for (size_t i = 0; i < rest.size(); ++i) {
    CHECK(rest[i].as_int() > 0);
    CHECK(learning[i].as_int() + counter_slack >= rest[i].as_int());
  }
  const bool generative = cfg.method == "tdgr" || cfg.method == "dgr" || cfg.method == "cril";
  CHECK(m.at("generator").is_null() == !generative);
  if (cfg.method == "tdgr" || cfg.method == "dgr" || cfg.method == "cril")
    CHECK(t.at("replay").as_double() > 0);
}

// A matrix entry with no value: null on disk, NaN in the metrics run_training returns.
bool absent(const json::Value& x) { return x.is_null() || std::isnan(x.as_double()); }

// The generator loss matrix: one row per stage, a finite loss exactly for the tasks seen so far.
void check_generator_losses(const json::Value& m, const std::vector<std::vector<int>>& seen_after) {
  const auto& g = m.at("generator_loss_matrix").as_array();
  REQUIRE(g.size() == seen_after.size());
  for (size_t s = 0; s < g.size(); ++s) {
    std::vector<int> finite;
    for (int k = 0; k < kNumTasks; ++k)
      if (!absent(g[s].at(k))) {
        finite.push_back(k);
        CHECK(std::isfinite(g[s].at(k).as_double()));
        CHECK(g[s].at(k).as_double() > 0);
      }
    CHECK_MESSAGE(finite == seen_after[s], "stage " << s);
  }
}

// Every model of two checkpoints equal to the bit: parameters and buffers (the GAN's BatchNorm statistics).
void check_same_models(const CheckpointData& ca, const CheckpointData& cb) {
  REQUIRE(ca.models.size() == cb.models.size());
  for (size_t m = 0; m < ca.models.size(); ++m) {
    CAPTURE(ca.models[m].name);
    REQUIRE(ca.models[m].params.size() == cb.models[m].params.size());
    for (size_t t = 0; t < ca.models[m].params.size(); ++t)
      CHECK(ca.models[m].params[t].data == cb.models[m].params[t].data);
    REQUIRE(ca.models[m].buffers.size() == cb.models[m].buffers.size());
    for (size_t t = 0; t < ca.models[m].buffers.size(); ++t)
      CHECK(ca.models[m].buffers[t].data == cb.models[m].buffers[t].data);
  }
}

std::vector<std::vector<int>> cw10_seen() {
  std::vector<std::vector<int>> seen;
  for (int s = 0; s < 10; ++s) {
    std::vector<int> v;
    for (int k = 0; k <= s; ++k) v.push_back(k);
    seen.push_back(v);
  }
  return seen;
}
}  // namespace

// replay_fidelity: one object a stage, with the measures of every task seen so far (tdgr, dgr).
void check_fidelity(const json::Value& m) {
  const auto& rows = m.at("replay_fidelity").as_array();
  REQUIRE(rows.size() == 10);
  for (size_t s = 0; s < rows.size(); ++s) {
    CHECK(rows[s].size() == s + 1);
    for (const auto& [task, f] : rows[s].as_object()) {
      CAPTURE(task);
      for (const char* k :
           {"spread_ratio", "coverage", "coverage_floor", "precision", "precision_floor", "channel_distance"})
        CHECK((std::isfinite(f.at(k).as_double()) && f.at(k).as_double() >= 0));
      CHECK(f.at("windows").as_int() > 0);
    }
  }
}

TEST_CASE("smoke runs of tdgr, dgr and cril on cw10: metrics.json and replay records") {
  begin_case("cw10-replay");
  for (const std::string method : {"tdgr", "dgr", "cril"}) {
    CAPTURE(method);
    const RunConfig cfg = smoke(method);
    const std::string dir = out_dir("cw10-" + method);
    const json::Value m = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
    check_shape(m, cfg, 10);
    CHECK(m.at("generator").as_string() == "diffusion");
    check_generator_losses(m, cw10_seen());
    const json::Value on_disk = json::parse_file(dir + "/metrics.json");
    if (method == "cril")
      CHECK(on_disk.at("replay_fidelity").is_null());
    else
      check_fidelity(on_disk);
    CHECK(on_disk.at("binary").at("commit").as_string().size() > 0);
    CHECK(json::dump(on_disk.at("success_matrix")) == json::dump(m.at("success_matrix")));
    // Replay before every stage but the first, of every task seen before it, at least the budget.
    const auto replays = records(dir, "replay");
    REQUIRE(replays.size() == 9);
    for (size_t i = 0; i < replays.size(); ++i) {
      const json::Value& r = replays[i];
      CHECK(r.at("stage").as_int() == static_cast<long long>(i + 1));
      CHECK(r.at("tasks").size() == i + 1);
      const double real = r.at("real_pairs").as_double(), gen = r.at("generated_states").as_double();
      CHECK(gen >= std::ceil(0.9 * real / 0.1) - 1e-9);
      CHECK(gen / (gen + real) >= 0.9 - 1e-9);
      CHECK(gen / (gen + real) < 0.99);  // rounding up to whole trajectories stays modest
    }
  }
}

TEST_CASE("tdgr: --first-stage-epochs trains the learner longer at the first stage only") {
  begin_case("first-stage-epochs");
  RunConfig cfg = smoke("tdgr");
  cfg.learner.epochs_per_stage = 1;
  cfg.learner.first_stage_epochs = 3;
  const std::string dir = out_dir("tdgr");
  run_training(cfg, RunOptions{dir, false, true, 2});
  std::vector<std::int64_t> epochs_by_stage(2, 0);
  for (const json::Value& r : records(dir, "learner")) {
    const std::int64_t s = r.at("stage").as_int();
    REQUIRE((s == 0 || s == 1));
    epochs_by_stage[s] = std::max(epochs_by_stage[s], r.at("epochs").as_int());
  }
  CHECK(epochs_by_stage[0] == 3);
  CHECK(epochs_by_stage[1] == 1);
  CHECK(json::parse_file(dir + "/config.json").at("learner").at("first_stage_epochs").as_int() == 3);
}

TEST_CASE("tdgr --replay oracle: real trajectories through the same budget, no generator trained") {
  begin_case("oracle");
  RunConfig cfg = smoke("tdgr");
  cfg.replay.source = ReplaySource::Oracle;
  const std::string dir = out_dir("oracle");
  const json::Value m = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
  check_shape(m, cfg, 10);
  CHECK(m.at("timing_s").at("generator").as_double() == 0);
  const auto replays = records(dir, "replay");
  REQUIRE(replays.size() == 9);
  for (const json::Value& r : replays) {
    const double real = r.at("real_pairs").as_double(), gen = r.at("generated_states").as_double();
    CHECK(gen >= std::ceil(0.9 * real / 0.1) - 1e-9);
    CHECK(r.at("generated_windows").as_int() == 0);
  }
  CHECK(records(dir, "generator").empty());
  CHECK(json::parse_file(dir + "/metrics.json").at("replay_fidelity").is_null());
  CHECK(fs::exists(dir + "/export/policy.tdgrp"));
  CHECK(!fs::exists(dir + "/export/generator.tdgrg"));
  // a diagnostic for the window methods only
  RunConfig bad = smoke("cril");
  bad.replay.source = ReplaySource::Oracle;
  CHECK_THROWS_WITH(run_training(bad, RunOptions{out_dir("oracle-cril"), false, true, 0}),
                    doctest::Contains("--replay oracle"));
}

TEST_CASE("smoke runs of finetune and multitask have no generator") {
  begin_case("cw10-basic");
  for (const std::string method : {"finetune", "multitask"}) {
    CAPTURE(method);
    const RunConfig cfg = smoke(method);
    const json::Value m = to_json(run_training(cfg, RunOptions{out_dir("cw10-" + method), false, true, 0}));
    check_shape(m, cfg, method == "multitask" ? 1 : 10);
    CHECK(m.at("generator_loss_matrix").is_null());
    CHECK(m.at("timing_s").at("replay").as_double() == 0);
  }
}

TEST_CASE("tdgr on cw20 replays all ten tasks in the second pass and dgr on bb10 the tasks met so far") {
  begin_case("cw20-bb10");
  {
    RunConfig cfg = smoke("tdgr", Benchmark::CW20);
    cfg.eval.max_steps = 5;
    const std::string dir = out_dir("cw20-tdgr");
    const json::Value m = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
    check_shape(m, cfg, 20);
    const auto replays = records(dir, "replay");
    REQUIRE(replays.size() == 19);
    CHECK(replays[8].at("tasks").size() == 9);   // before stage 10 (pass 1, peg-unplug-side)
    CHECK(replays[9].at("tasks").size() == 10);  // pass 2 replays every task, the current one too
  }
  {
    RunConfig cfg = smoke("dgr", Benchmark::BB10);
    const std::string dir = out_dir("bb10-dgr");
    const json::Value m = to_json(run_training(cfg, RunOptions{dir, false, true, 0}));
    check_shape(m, cfg, 10);
    // bucket k holds demonstrations of tasks k-1, k and k+1 (2 per task: bb10 gives the middle
    // third of each task's to bucket k), so the generator has seen tasks 0 .. k+1 after bucket k
    std::vector<std::vector<int>> seen;
    const auto& stages = m.at("generator_loss_matrix").as_array();
    for (size_t s = 0; s < stages.size(); ++s) {
      int finite = 0;
      for (int k = 0; k < kNumTasks; ++k) finite += !absent(stages[s].at(k));
      CHECK(finite >= static_cast<int>(s) + 1);
    }
  }
}

TEST_CASE("tdgr: stop after 3 stages, resume, and match the uninterrupted run") {
  begin_case("resume");
  const RunConfig cfg = smoke("tdgr");
  const json::Value a = to_json(run_training(cfg, RunOptions{out_dir("tdgr-whole"), false, true, 0}));
  const std::string part = out_dir("tdgr-part");
  run_training(cfg, RunOptions{part, false, true, 3});
  const json::Value b = to_json(run_training(RunConfig{}, RunOptions{part, true, true, 0}));
  for (const char* k : {"success_matrix", "generator_loss_matrix", "average_success"})
    CHECK_MESSAGE(json::dump(a.at(k)) == json::dump(b.at(k)), k);
}

TEST_CASE(
    "gan: tdgr, dgr and cril with --generator gan replay GAN states, stop, resume, and match to the bit") {
  begin_case("gan");
  for (const char* method : {"tdgr", "dgr", "cril"}) {
    CAPTURE(std::string(method));
    RunConfig cfg = smoke(method);
    cfg.replay.generator = GeneratorFamily::Gan;
    const std::string whole = out_dir(std::string(method) + "-whole"),
                      part = out_dir(std::string(method) + "-part");
    const json::Value a = to_json(run_training(cfg, RunOptions{whole, false, true, 0}));
    CHECK(a.at("generator").as_string() == "gan");
    CHECK(a.at("generator_loss_matrix").is_null());  // figure 4 is the diffusion loss
    const std::vector<json::Value> replay = records(whole, "replay");
    REQUIRE(replay.size() == 9);
    CHECK(replay.back().at("tasks").size() == 9);
    CHECK(replay.back().at("generated_states").as_int() > 0);
    run_training(cfg, RunOptions{part, false, true, 3});
    const json::Value b = to_json(run_training(RunConfig{}, RunOptions{part, true, true, 0}));
    CHECK(json::dump(a.at("success_matrix")) == json::dump(b.at("success_matrix")));
    // every model of the last checkpoint, the GAN's critic and BatchNorm statistics included
    const CheckpointData ca = load_checkpoint(whole + "/checkpoints/stage-010.tdgrc");
    check_same_models(ca, load_checkpoint(part + "/checkpoints/stage-010.tdgrc"));
    bool has_critic = false;
    for (const ModelState& m : ca.models)
      has_critic = has_critic || m.name.find("critic") != std::string::npos;
    CHECK(has_critic);
  }
}

// The learner's and the generator's splits of --threads (learner_threads): on 4 threads a t-DGR run's
// learner runs on 2 beside the generator's team of 2 (CRIL's learner on 2 beside its dynamics model and
// start generator); neither may change a number.
TEST_CASE(
    "tdgr and cril: 4 threads (the learner on 2, the rest beside it) give the 1-thread run to the bit") {
  begin_case("threads");
  for (const char* method : {"tdgr", "cril"}) {
    CAPTURE(std::string(method));
    RunConfig one = smoke(method);
    one.threads = 1;
    RunConfig four = one;
    four.threads = 4;
    CHECK(learner_threads(four) == 2);
    const std::string a_dir = out_dir(std::string(method) + "-1"),
                      b_dir = out_dir(std::string(method) + "-4");
    const json::Value a = to_json(run_training(one, RunOptions{a_dir, false, true, 0}));
    const json::Value b = to_json(run_training(four, RunOptions{b_dir, false, true, 0}));
    CHECK(json::dump(a.at("success_matrix")) == json::dump(b.at("success_matrix")));
    check_same_models(load_checkpoint(a_dir + "/checkpoints/stage-010.tdgrc"),
                      load_checkpoint(b_dir + "/checkpoints/stage-010.tdgrc"));
  }
}
