#pragma once
// Which windows a replay generates, and which of their frames become learner samples. One plan serves
// the trainer's t-DGR and DGR and the replay benchmark, so both generate the same thing.
#include <functional>
#include <vector>

#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/window_generator.hpp"

namespace tdgr {

struct ReplayPlan {
  std::vector<int> tasks;         // per window: its task
  std::vector<double> starts;     // per window: its trajectory start (empty without time conditioning)
  std::vector<WindowSlot> slots;  // per window: the frames that are new samples
  long long states() const;
};

// At least `share` generated states of each task in `replayed`. Time-conditioned (t-DGR): whole
// trajectories of the task's recorded maximum length L, every timestep once (trajectory_windows), as
// many trajectories as cover the share. Otherwise (DGR): ceil(share / H) i.i.d. windows, every frame a
// sample.
ReplayPlan plan_replay(const WindowGenerator& gen, const std::vector<int>& replayed, long long share);
// The same plan for any generator of H-state windows: max_length(k) is the task's recorded maximum
// length (the GAN generators' H is 1: t-DGR then generates every timestep 0 .. L - 1 once per trajectory).
ReplayPlan plan_replay(int horizon, bool time_conditioned, const std::function<int(int)>& max_length,
                       const std::vector<int>& replayed, long long share);

// The new frames of every planned window of `generated` (sampled from `plan`), as learner inputs in
// plan order.
nn::Matrix<float> planned_inputs(const WindowSet& generated, const ReplayPlan& plan);
// The same rows written to rows [row, row + plan.states()) of `inputs` (49 columns).
void write_planned_inputs(const WindowSet& generated, const ReplayPlan& plan, nn::Matrix<float>& inputs,
                          Eigen::Index row);

}  // namespace tdgr
