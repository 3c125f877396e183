#pragma once
// metrics.json as a type: what a run has measured so far (../shared/spec/run-format.md). The run
// (trainer/run.cpp) fills one RunMetrics stage by stage and writes it; `tdgr report`, `tdgr ablate`,
// `tdgr train`'s summary, the figures and export read it back through run_metrics_from_json, so a key
// is spelled in one place. Writing is byte-identical to the untyped JSON the run built before.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trainer/json.hpp"
#include "trainer/metrics.hpp"
#include "trainer/replay/replay_fidelity.hpp"

namespace tdgr {

// Seconds spent in each part of the run (timing_s); learner and generator overlap in replay methods.
struct RunTiming {
  double replay = 0, learner = 0, generator = 0, eval = 0;
  double total = 0;  // wall time, all sessions of a resumed run together
};

// One stage's replay fidelity, one entry per replayed task (written as an object keyed by task name).
using StageFidelity = std::vector<TaskFidelity>;

struct RunMetrics {
  std::string benchmark, method, preset;
  std::string generator;  // the method's generator family; "" (null on disk) for a method without one
  std::uint64_t seed = 0;
  bool complete = false;
  std::vector<std::string> tasks;   // the task names, in one-hot order
  std::vector<std::string> stages;  // every stage's name, done or not
  int episodes_per_task = 0;
  SuccessMatrix success_matrix;  // one row per stage done; NaN (null on disk) = not evaluated
  ContinualMetrics summary;      // from success_matrix (and the reference run)
  std::string reference_run;     // "" (null on disk): none
  // The generator's loss on each task's real data after each stage; absent (null) for methods without
  // a generator.
  std::optional<SuccessMatrix> generator_loss_matrix;
  // Per stage; absent (null) for methods that do not measure their replay.
  std::optional<std::vector<StageFidelity>> replay_fidelity;
  RunTiming timing;
  std::vector<long long> per_stage_peak_rss_bytes;
  // The same peak over the stage's learning alone (replay, learner, generator), before its evaluation and
  // measures, whose share grows with the tasks evaluated; empty in runs from before it.
  std::vector<long long> per_stage_learning_peak_rss_bytes;
  // Resident memory at each stage's start, once freed heap is handed back: what the run holds between
  // stages (its data, models and caches), the floor under the stage's peak; empty in runs from before it.
  std::vector<long long> per_stage_start_rss_bytes;
  json::Value binary;  // build_info's binary_info() of the binary that wrote the file

  int stages_done() const { return static_cast<int>(success_matrix.size()); }
  long long peak_rss_bytes() const;  // the largest stage's
};

json::Value to_json(const RunMetrics& m);
// One stage's replay_fidelity entry: an object keyed by task name (also the progress log's).
json::Value stage_fidelity_to_json(const StageFidelity& stage);
// Reads metrics.json's content; errors name the source and key (json::Value's labels). Keys that
// runs before the key existed lack read as absent.
RunMetrics run_metrics_from_json(const json::Value& v);
// Reads RUN_DIR/metrics.json.
RunMetrics load_run_metrics(const std::string& run_dir);

}  // namespace tdgr
