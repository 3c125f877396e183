#pragma once
// The continual-learning protocol: config -> data -> for each stage: learn -> evaluate -> metrics ->
// checkpoint. RUN_DIR layout: ../shared/spec/run-format.md.
#include <string>

#include "trainer/run_config.hpp"
#include "trainer/run_metrics.hpp"

namespace tdgr {

struct RunOptions {
  std::string out_dir;
  bool resume = false;        // continue after the newest complete checkpoint in out_dir
  bool quiet = false;         // no status line on stderr
  int stop_after_stages = 0;  // > 0: stop (as if killed) once this many stages are done; for tests
  // Whatever out_dir holds: nothing is started, a stopped run of the same configuration resumed, a
  // finished one read back (a sweep's command, the same on every attempt: tdgr train --continue).
  bool continue_run = false;
};

// Runs (or resumes) a training run and returns what its metrics.json holds at the end. Throws
// std::runtime_error with one clear line on bad input.
RunMetrics run_training(RunConfig cfg, const RunOptions& opt);

// "" when the run in `dir` (its configuration `stored`) is the run `given` asks for; otherwise the fields
// that differ. A given data path is taken from the working directory, and none matches the demonstrations
// the run collected into its folder.
std::string run_configuration_difference(const RunConfig& stored, RunConfig given, const std::string& dir);

// Reads a `--method single` run's per-task success, s_ref for forward transfer.
std::vector<double> load_reference_success(const std::string& run_dir);

}  // namespace tdgr
