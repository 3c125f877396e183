#pragma once
// tdgr export: a run's learner as a policy file (schema/policy.fbs, RUN_DIR/export/policy.tdgrp) and,
// for t-DGR and DGR, its generator's EMA weights as a generator file (schema/generator.fbs,
// RUN_DIR/export/generator.tdgrg), both written through a temporary file and a rename. Every
// `tdgr train` exports its last stage at the end.
#include <cstdint>
#include <string>
#include <vector>

#include "tdgr/mlp.hpp"
#include "tdgr/reset_obs.hpp"

namespace tdgr {

// What a policy file records about where it came from (schema/policy.fbs Provenance).
struct PolicyProvenance {
  std::string run_dir, benchmark, method, preset, stage_name;
  std::uint64_t run_seed = 1;
  int stage = 0;
  int eval_episodes = 0, eval_max_steps = 0;
  std::vector<double> trainer_success;   // per CW10 task; negative = not evaluated (empty: none)
  ResetObs reset_obs = ResetObs::fresh;  // how the trainer's evaluation started its episodes
};

// A policy file for an MLP over the CW10 input (39 observations, then the ten tasks' one-hot) with
// actions clipped to [-1, 1]. The weights are copied from the view as they are, with the layers' owner
// masks where the view has them; task_owner_limit (per CW10 task, PackNet's) is given with masks only.
// int8: every layer's weights quantised per output row (trainer/quantize.hpp; schema_version 3); not
// with masks.
std::string policy_file_bytes(const MlpView& mlp, const PolicyProvenance& provenance,
                              const std::vector<int>& task_owner_limit = {}, bool int8 = false);

struct ExportOptions {
  std::string run_dir;
  int stage = 0;        // stages done of the checkpoint to export; 0 = the newest complete checkpoint
  std::string out_dir;  // default RUN_DIR/export
  bool quiet = false;   // no summary on stdout
  // Also the policy as C source for flash (tdgr/model_source.hpp): OUT/NAME.h and OUT/NAME.c; empty: not.
  std::string c_source_name;
  bool int8 = false;  // the policy's weights as int8 (per-row scales), a quarter of the bytes
};

struct ExportResult {
  int stage = 0;
  std::string checkpoint, policy_path, generator_path;  // generator_path empty without a generator
  std::string c_header_path, c_source_path;             // empty without ExportOptions::c_source_name
  long long policy_params = 0, generator_params = 0;
};

// Throws std::runtime_error with one clear line (naming the run, checkpoint or field) on bad input.
ExportResult export_run(const ExportOptions& opt);

}  // namespace tdgr

namespace tdgr {
// tdgr export (trainer/cli/export_command.cpp): export_run with the summary printed; returns the exit code.
int run_export(const ExportOptions& opt);
}  // namespace tdgr
