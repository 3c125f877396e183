// A training run stopped after a stage and resumed reaches the same metrics as an uninterrupted run
// (timings and memory figures aside), and the run directory holds what run-format.md lists.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "trainer/atomic_file.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/collect.hpp"
#include "trainer/json.hpp"
#include "trainer/run.hpp"
#include "trainer/run_folder.hpp"
#include "trainer/run_lock.hpp"

using namespace tdgr;
namespace fs = std::filesystem;

namespace {
std::string tmp_dir(const std::string& name) {
  const std::string d = std::string(TDGR_TEST_TMP) + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Collects `per_task` demonstrations a task into dir/demos.tdgrd and returns its path.
std::string tiny_dataset(const std::string& dir, int per_task) {
  CollectOptions co;
  co.per_task = per_task;
  save_dataset(dir + "/demos.tdgrd", collect_demonstrations(co, nullptr));
  return dir + "/demos.tdgrd";
}

RunConfig tiny_config(const std::string& data) {
  RunConfig c = preset_config("smoke");
  c.data.path = data;
  c.learner.hidden = {32, 32};
  c.eval.episodes = 1;
  c.eval.max_steps = 60;
  c.learner.epochs_per_stage = 2;
  return c;
}

// What must agree between two runs: everything but wall time and memory.
json::Value comparable(json::Value m) {
  m.set("timing_s", nullptr);
  m.set("peak_rss_bytes", nullptr);
  m.set("per_stage_peak_rss_bytes", nullptr);
  m.set("per_stage_learning_peak_rss_bytes", nullptr);
  m.set("per_stage_start_rss_bytes", nullptr);
  return m;
}
}  // namespace

TEST_CASE("train: stop after 4 stages, resume, and match the uninterrupted run") {
  const std::string dir = tmp_dir("resume");
  const RunConfig cfg = tiny_config(tiny_dataset(dir, 2));

  RunOptions whole{dir + "/whole", false, true, 0};
  const json::Value a = to_json(run_training(cfg, whole));
  CHECK(a.at("complete").as_bool());
  CHECK(a.at("success_matrix").size() == 10);

  RunOptions part{dir + "/part", false, true, 4};
  const json::Value p = to_json(run_training(cfg, part));
  CHECK_FALSE(p.at("complete").as_bool());
  CHECK(p.at("stages_done").as_int() == 4);
  CHECK(fs::exists(dir + "/part/checkpoints/stage-004.tdgrc"));
  // starting again without --resume is refused
  CHECK_THROWS_WITH_AS(run_training(cfg, part), doctest::Contains("already holds a run"), std::runtime_error);

  RunOptions resume{dir + "/part", true, true, 0};
  const json::Value b = to_json(run_training(RunConfig{}, resume));
  CHECK(b.at("complete").as_bool());
  CHECK(json::dump(comparable(a)) == json::dump(comparable(b)));
  const json::Value on_disk = json::parse_file(dir + "/part/metrics.json");
  CHECK(json::dump(comparable(on_disk)) == json::dump(comparable(b)));
  for (const char* f : {"config.json", "progress.jsonl", "metrics.json", "checkpoints/stage-010.tdgrc"})
    CHECK_MESSAGE(fs::exists(dir + "/part/" + f), f);
}

TEST_CASE("train: a torn newest checkpoint falls back to the one before") {
  const std::string dir = tmp_dir("torn");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 1));
  cfg.learner.epochs_per_stage = 1;
  run_training(cfg, RunOptions{dir + "/run", false, true, 3});
  fs::resize_file(dir + "/run/checkpoints/stage-003.tdgrc", 100);  // as if killed mid-write
  const json::Value m = to_json(run_training(RunConfig{}, RunOptions{dir + "/run", true, true, 0}));
  CHECK(m.at("complete").as_bool());
}

TEST_CASE(
    "train: a damaged newest checkpoint (a flipped byte, a zeroed block) is skipped for the one before") {
  const std::string dir = tmp_dir("damaged");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 1));
  cfg.learner.epochs_per_stage = 1;
  const json::Value whole = to_json(run_training(cfg, RunOptions{dir + "/whole", false, true, 0}));
  for (const bool zero_block : {false, true}) {
    const std::string run = dir + (zero_block ? "/zeroed" : "/flipped");
    run_training(cfg, RunOptions{run, false, true, 3});
    const std::string path = run + "/checkpoints/stage-003.tdgrc";
    std::string bytes = read_file(path);
    REQUIRE(bytes.size() > 3 * 4096);
    if (zero_block)
      std::fill(bytes.begin() + static_cast<long>(bytes.size() / 2),
                bytes.begin() + static_cast<long>(bytes.size() / 2 + 4096), '\0');
    else
      bytes[bytes.size() / 2] ^= 0x10;  // before checksums, such a file resumed silently with other weights
    write_file_atomic(path, bytes);
    CHECK_THROWS_WITH_AS(load_checkpoint(path),
                         doctest::Contains("checksum mismatch: the checkpoint is damaged"),
                         std::runtime_error);
    const json::Value m = to_json(run_training(RunConfig{}, RunOptions{run, true, true, 0}));
    CHECK(m.at("complete").as_bool());
    // Resumed from stage 2, so the run ends exactly as the uninterrupted one.
    CHECK(json::dump(comparable(m)) == json::dump(comparable(whole)));
  }
}

TEST_CASE("config: a config.json from before the U-net layout's rename reads with today's name") {
  RunConfig c = preset_config("smoke");
  c.replay.unet = "quarter";
  json::Value v = to_json(c);
  CHECK(v.at("replay").at("unet").as_string() == "quarter");
  v.at("replay").set("unet", "default");  // what such a run wrote
  CHECK(config_from_json(v).replay.unet == "quarter");
  CHECK(json::dump(to_json(config_from_json(v))) == json::dump(to_json(c)));
}

TEST_CASE("train: oewc stops after 3 stages, resumes with its anchor, and matches the uninterrupted run") {
  const std::string dir = tmp_dir("oewc");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 2));
  cfg.method = "oewc";
  cfg.ewc.lambda = 1e4;  // strong enough to move the weights of this tiny run
  const json::Value a = to_json(run_training(cfg, RunOptions{dir + "/whole", false, true, 0}));
  run_training(cfg, RunOptions{dir + "/part", false, true, 3});
  const json::Value b = to_json(run_training(RunConfig{}, RunOptions{dir + "/part", true, true, 0}));
  CHECK(json::dump(comparable(a)) == json::dump(comparable(b)));
  CHECK(fs::exists(dir + "/whole/export/policy.tdgrp"));
  // the checkpoints carry the anchor, and it changes what is learnt: without it the weights end elsewhere
  auto learner_weights = [](const std::string& run) {
    const CheckpointData ck = load_checkpoint(run + "/checkpoints/stage-010.tdgrc");
    std::vector<float> w;
    bool anchor = false;
    for (const ModelState& m : ck.models) {
      anchor = anchor || m.name == "ewc/anchor";
      if (m.name == "learner")
        for (const TensorData& t : m.params) w.insert(w.end(), t.data.begin(), t.data.end());
    }
    CHECK(anchor);
    return w;
  };
  cfg.ewc.lambda = 0;
  run_training(cfg, RunOptions{dir + "/no-anchor", false, true, 0});
  CHECK(learner_weights(dir + "/whole") == learner_weights(dir + "/part"));
  CHECK(learner_weights(dir + "/whole") != learner_weights(dir + "/no-anchor"));
}

TEST_CASE("train: a run resumes from another working directory and after its folder moved") {
  const std::string dir = fs::absolute(tmp_dir("moved")).string();
  RunConfig cfg = tiny_config("");
  cfg.data.demos_per_task = 1;  // collected into the run folder
  cfg.learner.epochs_per_stage = 1;
  cfg.keep_checkpoints = 2;
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  run_training(cfg, RunOptions{"run", false, true, 3});
  fs::current_path(cwd);
  // only the two newest checkpoints are kept
  CHECK(!fs::exists(dir + "/run/checkpoints/stage-001.tdgrc"));
  CHECK(fs::exists(dir + "/run/checkpoints/stage-002.tdgrc"));
  CHECK(fs::exists(dir + "/run/checkpoints/stage-003.tdgrc"));
  CHECK(fs::path(json::parse_file(dir + "/run/config.json").at("data").at("path").as_string()).is_absolute());
  fs::rename(dir + "/run", dir + "/moved");
  const RunMetrics m = run_training(RunConfig{}, RunOptions{dir + "/moved", true, true, 0});
  CHECK(m.complete);
  CHECK(json::parse_file(dir + "/moved/config.json").at("data").at("path").as_string() ==
        dir + "/moved/demos.tdgrd");
  CHECK(RunFolder(dir + "/moved").checkpoint_files().size() == 2);
}

TEST_CASE("train: packnet resumes with its masks, and no later stage moves an earlier stage's weight") {
  const std::string dir = tmp_dir("packnet");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 2));
  cfg.method = "packnet";
  const json::Value a = to_json(run_training(cfg, RunOptions{dir + "/whole", false, true, 0}));
  run_training(cfg, RunOptions{dir + "/part", false, true, 3});
  const json::Value b = to_json(run_training(RunConfig{}, RunOptions{dir + "/part", true, true, 0}));
  CHECK(json::dump(comparable(a)) == json::dump(comparable(b)));
  auto stage_state = [&](int stage, const char* model) {
    const CheckpointData ck = load_checkpoint(RunFolder(dir + "/whole").checkpoint_path(stage));
    for (const ModelState& m : ck.models)
      if (m.name == model) return m;
    FAIL("no model " << model);
    return ModelState{};
  };
  const ModelState last = stage_state(10, "learner");
  // Through the real run's checkpoints: each stage's owned weights, and the biases after stage 1, are the
  // same bits at the end of every later stage.
  const ModelState owners = stage_state(10, "packnet/owner");
  for (int s = 1; s <= 9; ++s) {
    const ModelState then = stage_state(s, "learner");
    int layer = 0;
    for (size_t i = 0; i < then.params.size(); ++i) {
      const TensorData& t = then.params[i];
      const TensorData& now = last.params[i];
      if (t.name.find(".bias") != std::string::npos) {
        CHECK_MESSAGE(t.data == now.data, t.name, " after stage ", s);
        continue;
      }
      const std::vector<float>& own = owners.params[static_cast<size_t>(layer++)].data;
      long kept = 0;
      for (size_t j = 0; j < own.size(); ++j)
        if (own[j] <= static_cast<float>(s - 1)) {
          REQUIRE(t.data[j] == now.data[j]);
          ++kept;
        }
      CHECK(kept > 0);
    }
  }
  CHECK(fs::exists(dir + "/whole/export/policy.tdgrp"));
}

TEST_CASE("train: a run whose loss turns non-finite stops with one line and is never called complete") {
  const std::string dir = tmp_dir("diverged");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 1));
  cfg.learner.lr = 1e12;  // Adam's steps of ~lr overflow the activations within a few steps
  CHECK_THROWS_WITH_AS(run_training(cfg, RunOptions{dir + "/run", false, true, 0}),
                       doctest::Contains("learner: the training loss is not finite at epoch 1"),
                       std::runtime_error);
  if (fs::exists(dir + "/run/metrics.json"))
    CHECK_FALSE(json::parse_file(dir + "/run/metrics.json").at("complete").as_bool());
  CHECK_FALSE(fs::exists(dir + "/run/export/policy.tdgrp"));
}

TEST_CASE("train: a checkpoint holding a NaN is refused at load, naming the tensor, and skipped on resume") {
  const std::string dir = tmp_dir("nan-checkpoint");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 1));
  cfg.learner.epochs_per_stage = 1;
  run_training(cfg, RunOptions{dir + "/run", false, true, 2});
  const std::string path = dir + "/run/checkpoints/stage-002.tdgrc";
  CheckpointData ck = load_checkpoint(path);
  for (ModelState& m : ck.models)
    if (m.name == "learner") m.params[2].data[5] = std::numeric_limits<float>::quiet_NaN();
  save_checkpoint(path, ck);  // with a valid checksum: as a faulty producer would write it
  CHECK_THROWS_WITH_AS(
      load_checkpoint(path),
      doctest::Contains("stage-002.tdgrc: model 'learner': params 'fc1.weight'[5]: not a finite number"),
      std::runtime_error);
  // Resuming takes the good checkpoint before it (stage 1) and finishes.
  CHECK(to_json(run_training(RunConfig{}, RunOptions{dir + "/run", true, true, 0})).at("complete").as_bool());
}

TEST_CASE("train: one writer per run folder, a killed writer's lock and temporaries do not block the next") {
  const std::string dir = tmp_dir("lock");
  RunConfig cfg = tiny_config(tiny_dataset(dir, 1));
  cfg.learner.epochs_per_stage = 1;
  const std::string run = dir + "/run";
  {
    const RunLock other(run);  // another writer holds the folder
    CHECK_THROWS_WITH_AS(run_training(cfg, RunOptions{run, false, true, 1}),
                         doctest::Contains("is writing this run; wait for it to finish or use another --out"),
                         std::runtime_error);
    const std::string holder = "another tdgr (pid " + std::to_string(::getpid()) + ")";
    CHECK_THROWS_WITH_AS(RunLock{run}, doctest::Contains(holder.c_str()), std::runtime_error);
  }
  // a writer killed while holding the lock (and while writing its first checkpoint)
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    RunLock held(run);
    std::FILE* f = std::fopen((run + "/checkpoints/stage-001.tdgrc.tmp.4242").c_str(), "wb");
    if (!f) {
      fs::create_directories(run + "/checkpoints");
      f = std::fopen((run + "/checkpoints/stage-001.tdgrc.tmp.4242").c_str(), "wb");
    }
    if (f) std::fputs("half a checkpoint", f), std::fclose(f);
    ::_exit(0);  // no destructor runs: the kernel drops the lock
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(fs::exists(run + "/checkpoints/stage-001.tdgrc.tmp.4242"));
  // the folder is not wedged: a fresh run starts there, and the temporary is gone
  const json::Value m = to_json(run_training(cfg, RunOptions{run, false, true, 1}));
  CHECK(m.at("stages_done").as_int() == 1);
  CHECK_FALSE(fs::exists(run + "/checkpoints/stage-001.tdgrc.tmp.4242"));
  CHECK(fs::exists(run + "/checkpoints/stage-001.tdgrc"));
}
