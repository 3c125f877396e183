#pragma once
// How faithful is a generator's replay of a task? Measured against held-out real trajectories of the
// task (never trained on), on windows at a grid of trajectory timesteps, with the run's sampler.
//
//   spread_ratio      within-timestep spread of generated over real: for every start j of the grid, frame h
//                     and channel c that varies in the task, the standard deviation over windows; the
//                     ratio of the sums. 1 is the data's variety, 0 a generator that replays one window
//                     per timestep (the mean). Without trajectory-time conditioning (DGR) the spread is
//                     pooled over the whole set instead.
//   coverage          mean over held-out real windows of the RMS distance (raw state units) to the
//                     nearest generated window: high when real behaviours are missing from the replay.
//   precision         mean over generated windows of the RMS distance to the nearest held-out window:
//                     high when the replay holds states no real trajectory has.
//   *_floor           the same two numbers for as many real training windows as were generated (at the
//                     same starts): what a perfect generator would score at this set size.
//   channel_distance  mean over varying channels of the 1-D Wasserstein distance between generated and
//                     held-out values of the channel (every frame), in units of the held-out spread.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/dataset.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/json.hpp"
#include "trainer/replay/windows.hpp"

namespace tdgr {

class WindowGenerator;

struct TaskFidelity {
  int task = -1;
  int windows = 0;  // per set
  double spread_ratio = 0, coverage = 0, precision = 0, coverage_floor = 0, precision_floor = 0,
         channel_distance = 0;
};

// The real side of the measure for one task: held-out windows at a grid of starts, and as many training
// windows at the same starts (the floor).
struct FidelityProbe {
  int task = -1;
  WindowSet held_out, training;
};

// Windows of the task at starts 0, stride, 2 stride, ... up to the shortest of the chosen trajectories
// minus H: one per start from each of at most `trajectories` held-out and training trajectories.
// Throws if either set has no trajectory of the task.
FidelityProbe make_fidelity_probe(const Dataset& held_out, const Dataset& training, int task, int horizon,
                                  int trajectories = 20, int stride = 8);

// Compares a generated set (the probe's starts and size, any generator) with the probe. `timed`: the
// generator conditions on the trajectory timestep, so spreads compare start by start.
TaskFidelity measure_fidelity(const FidelityProbe& probe, const WindowSet& generated, bool timed);

// Samples the probe's (task, start) pairs from gen and measures them.
TaskFidelity generator_fidelity(WindowGenerator& gen, const FidelityProbe& probe,
                                const diffusion::SampleOptions& opt);

// metrics.json's form of one task's measures (the task is the key it is stored under, not a member).
json::Value fidelity_to_json(const TaskFidelity& f);
TaskFidelity fidelity_from_json(const json::Value& v, int task);
// "spread 0.84 cover 0.031/0.021 prec 0.029/0.020" means over tasks, for progress lines and tables.
std::string fidelity_summary(const std::vector<TaskFidelity>& tasks);

// Held-out expert trajectories a task for the probes (fewer when a run collects fewer demonstrations).
constexpr int kFidelityHeldOutPerTask = 20;
// Held-out demonstrations for the probes: `per_task` new expert trajectories a task from a seed
// stream disjoint from collection's and evaluation's, their first observations made as the run's data
// were (reset_obs).
Dataset collect_held_out(std::uint64_t data_seed, int per_task, int threads,
                         ResetObs reset_obs = ResetObs::fresh);

}  // namespace tdgr
