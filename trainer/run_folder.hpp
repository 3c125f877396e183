#pragma once
// The layout of a run directory, in one place:
//   config.json       the resolved configuration (run_config.hpp)
//   metrics.json      results so far (docs: run-format), rewritten after every stage
//   progress.jsonl    one line per event
//   generator_loss.svg  the paper's figure 4 (runs with a diffusion generator)
//   success_matrix.svg  the success matrix as a heatmap (task x stage)
//   task_success.svg    each task's success after each stage
//   demos.tdgrd       the demonstrations, when the run collected its own
//   checkpoints/stage-NNN.tdgrc   the state after NNN stages
//   export/           policy.tdgrp and generator.tdgrg (tdgr export)
// and the rule for resuming and exporting: the newest checkpoint that loads and verifies, a torn or
// corrupt newest file falling back to the one before with a warning.
#include <string>
#include <vector>

#include "trainer/checkpoint.hpp"

namespace tdgr {

class RunFolder {
 public:
  explicit RunFolder(std::string dir) : dir_(std::move(dir)) {}
  const std::string& dir() const { return dir_; }

  std::string config_path() const { return dir_ + "/config.json"; }
  std::string metrics_path() const { return dir_ + "/metrics.json"; }
  std::string progress_path() const { return dir_ + "/progress.jsonl"; }
  std::string generator_loss_figure_path() const { return dir_ + "/generator_loss.svg"; }
  std::string success_heatmap_path() const { return dir_ + "/success_matrix.svg"; }
  std::string task_success_figure_path() const { return dir_ + "/task_success.svg"; }
  std::string demos_path() const { return dir_ + "/demos.tdgrd"; }
  std::string checkpoint_dir() const { return dir_ + "/checkpoints"; }
  std::string export_dir() const { return dir_ + "/export"; }
  std::string checkpoint_path(int stages_done) const;

  // The checkpoint files present, oldest first.
  std::vector<std::string> checkpoint_files() const;
  // Whether checkpoints/ holds anything at all (a started run: a fresh `train` there is refused).
  bool checkpoint_dir_in_use() const;
  // The newest checkpoint that loads; false if none does (each one skipped is named on stderr).
  bool newest_checkpoint(CheckpointData* out, std::string* path) const;
  // Removes all but the `keep` newest checkpoints (keep <= 0: removes none).
  void prune_checkpoints(int keep) const;

 private:
  std::string dir_;
};

}  // namespace tdgr
