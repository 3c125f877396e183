#pragma once
// A sweep: runs over the product of a few axes (methods, seeds, replay ratios, any run flag), each in a
// folder of its own whose name comes from its axis values alone ("method-tdgr_seed-2"), so that a sweep
// grown by an axis value keeps the folders it had. A sweep file is JSON:
//   {"preset": "smoke",
//    "settings": {"data": "runs/cw10.tdgrd", "eval-episodes": 1},     every run's flags
//    "axes": {"method": ["tdgr", "dgr"], "seed": [1, 2, 3]}}         one run per combination
// Keys are `tdgr train`'s flags (with or without the leading "--"); values as config.json holds them.
// An axis value may also set several flags at once, an object of flags: "sampler": [{"sampler": "ddpm"},
// {"sampler": "ddim", "ddim-steps": 10}] (the axis's key is then only its name: "sampler-ddim-10").
// Relative paths (--data, --reference) are taken from the working directory and stored absolute.
// Every point runs as `tdgr train --continue --out OUT/runs/NAME ...`: the same command starts it,
// resumes it after a kill or a requeue, and does nothing once it is complete (trainer/sweep_runner.hpp).
#include <string>
#include <vector>

#include "trainer/json.hpp"
#include "trainer/run_config.hpp"

namespace tdgr {

struct SweepSetting {
  std::string flag;  // "--seed"
  json::Value value;
};

struct SweepAxis {
  std::string flag;                 // the flag each value sets; for object values, the axis's name
  std::vector<json::Value> values;  // a flag's value, or an object of flags and values
};

struct SweepSpec {
  std::string preset = "default";
  std::vector<SweepSetting> settings;  // every point's, after the preset
  std::vector<SweepAxis> axes;         // in naming order
};

struct SweepPoint {
  std::string name;                    // its folder under OUT/runs
  std::vector<SweepSetting> settings;  // the spec's settings, then this point's axis values
  RunConfig config;                    // resolved and validated
};

// Reads a sweep file; errors name the file and key.
SweepSpec load_sweep_file(const std::string& path);
// "seed=1,2,3" or "--method=tdgr,dgr" (a --axis flag); values are converted as the flag's field needs.
SweepAxis parse_axis(const std::string& text);
// A flag's value as a setting ("--seed", "3" -> 3), checked against the flag's field.
SweepSetting make_setting(const std::string& flag, const json::Value& value, const std::string& where);

// Every combination of the axes, first axis slowest; each config resolved (preset, settings, values) and
// validated. Throws naming the point for an invalid combination, and for two points with one name.
std::vector<SweepPoint> expand_sweep(const SweepSpec& spec);

// The point's `tdgr train` arguments after the binary: train --continue --out RUN_DIR --preset P
// [--FLAG VALUE]... [--threads T when threads > 0] --quiet.
std::vector<std::string> train_arguments(const SweepSpec& spec, const SweepPoint& point,
                                         const std::string& run_dir, int threads);

// Single-quoted for sh (a word with no special characters stays as it is).
std::string shell_quote(const std::string& word);

// What a run folder holds.
enum class RunState { not_started, stopped, complete };
struct RunStatus {
  RunState state = RunState::not_started;
  int stages_done = 0, stages = 0;
  double average_success = 0;  // complete runs
};
RunStatus run_status(const std::string& run_dir);
// "" when run_dir holds no run or a run of the point's configuration; otherwise what differs ("seed 1 vs 2"):
// a sweep whose settings changed must not take its old runs for finished points.
std::string other_configuration(const SweepPoint& point, const std::string& run_dir);

}  // namespace tdgr
