#pragma once
// The tdgr subcommands, kept out of the CLI11 translation unit (which is slow to compile).
#include <string>

#include "trainer/collect.hpp"
#include "trainer/run.hpp"
#include "trainer/run_config.hpp"
#include "trainer/sweep.hpp"
#include "trainer/toy.hpp"

namespace tdgr {

struct CollectArgs {
  std::string out;
  CollectOptions options;
  bool raw_actions = false;
  std::string reset_obs = "metaworld";
};

// tdgr train: preset first, then the flags the user gave (recorded by name in `overrides`).
struct TrainArgs {
  std::string preset = "default";
  RunConfig given;                     // values of the flags; only those named in overrides apply
  std::vector<std::string> overrides;  // flag names the user set
  RunOptions run;
};

// tdgr ablate STUDY: a sweep of one run per setting under --out (finished runs are reused, stopped ones
// resumed), then the study's table, printed and written to OUT/STUDY.md (and OUT/replay-ratio.svg).
//  replay-ratio: methods (default tdgr, dgr) x ratios (default 0.5 .. 0.9); the paper's table (d).
//  sampler:      t-DGR with each sampler (default ddpm, ddim:10, ddim:50, ddim:100): success and replay time.
struct AblateArgs {
  std::string study;
  TrainArgs base;  // preset and run flags shared by every run of the study
  std::vector<double> ratios;
  std::vector<std::string> methods;
  std::vector<std::string> samplers;
  int jobs = 1;  // runs at a time
};

// tdgr sweep [FILE]: the product of the file's axes and the --axis flags, one run folder per point under
// --out (trainer/sweep.hpp); run locally (--jobs), printed (--print-commands), written as a Slurm array
// (--slurm, --submit), or only listed (--status).
struct SweepArgs {
  std::string file;
  TrainArgs base;  // --out, --preset and run flags: every point's settings (after the file's)
  bool preset_given = false;
  std::vector<std::string> axes;  // "seed=1,2,3"
  int jobs = 1;
  bool print_commands = false, slurm = false, submit = false, status = false;
  std::string time_limit = "04:00:00", partition;
};

// The resolved configuration of tdgr train's flags (also the base of an ablation's runs).
RunConfig resolve_run_config(const TrainArgs& a);

int run_collect(CollectArgs args);
int run_ablate(const AblateArgs& args);
int run_sweep(const SweepArgs& args);
// The run flags given on the command line as settings of spec (replacing a setting of the same flag);
// returns --threads if given (the sweep's to split, not a setting), else 0.
int add_flag_settings(const TrainArgs& args, SweepSpec& spec);
int run_train(const TrainArgs& args);
// format: markdown (default) | csv | latex.
// memory_svg: also draw the runs' per-stage peak memory into this file; figures_dir: also draw each run's
// pictures (heatmap, per-task success, figure 4) into DIR/RUN.*.svg ("": not).
int run_report(const std::vector<std::string>& runs, const std::string& reference_run,
               const std::string& format = "markdown", const std::string& memory_svg = "",
               const std::string& figures_dir = "");
// compare: per task, the demonstrations' lengths, manipulation phase and held grip reading beside the
// reference data's and Meta-World's original scenes' (trainer/expert_phases.hpp).
// trace: "" or TASK[:K], one stored trajectory printed step by step.
int run_data_info(const std::string& path, bool compare = false, const std::string& trace = "");
// tdgr fidelity: the replay-fidelity table of a run's checkpoints (all, or the one after `stage` stages).
int run_fidelity(const std::string& run_dir, int stage);

// tdgr toy: the paper's figure 1 into DIR/toy.svg and DIR/toy.json.
struct ToyArgs {
  std::string out;
  ToyOptions options;
};
int run_toy(const ToyArgs& args);

}  // namespace tdgr
