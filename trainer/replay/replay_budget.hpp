#pragma once
// How much replay a stage gets, and how t-DGR lays its windows over a replayed trajectory.
#include <vector>

namespace tdgr {

// n = ceil(r |D| / (1 - r)) generated samples for |D| real ones, so that generated samples are the
// share r of the learner's data; shared equally by `tasks` replayed tasks (each gets ceil(n / tasks)).
long long replay_samples(double ratio, long long real);
long long replay_samples_per_task(double ratio, long long real, int tasks);

// One generated window of a replayed trajectory: it starts at trajectory timestep `start`, and frames
// [from, upto) of it are new (not covered by an earlier window of the trajectory).
struct WindowSlot {
  int start = 0, from = 0, upto = 0;
};

// Windows that cover timesteps 0 .. length - 1 exactly once: starts 0, H, 2H, ..., the last one moved
// back to end at length - 1 (its overlap with the one before is not reused). A trajectory shorter than
// H is one window at 0 of which the first `length` frames count.
std::vector<WindowSlot> trajectory_windows(int length, int horizon);

}  // namespace tdgr
