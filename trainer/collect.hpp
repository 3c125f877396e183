#pragma once
// Expert demonstrations as the reference collects them (cw10-tasks.md §0): run the scripted expert,
// stop at the first success, keep only successful rollouts and retry failures.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tdgr/reset_obs.hpp"

#include "trainer/dataset.hpp"

namespace tdgr {

struct CollectOptions {
  std::vector<std::string> tasks;  // empty: all ten, in CW10 order
  int per_task = 100;              // successful trajectories kept per task
  int max_steps = 200;
  int max_attempts_per_task = 0;  // 0: 10 x per_task
  bool clip_actions = true;       // store what the env executes; false stores the expert's raw output
  std::uint64_t seed = 1;
  // the first observation's previous frame (tdgr/task.hpp); metaworld carries it over between a task's
  // attempts, in their order (the default since issue 20's scenes; RunConfig says why)
  ResetObs reset_obs = ResetObs::metaworld;
  int threads = 2;  // tasks are spread over threads; the result does not depend on it
};

struct CollectSummary {
  std::string task;
  int kept = 0;
  int attempts = 0;  // episodes run; attempts - kept = retries
  double mean_length = 0;
  int min_length = 0, max_length = 0;
  double seconds = 0;
};

// The seed of the reset of the n-th attempt at a task; evaluation uses a disjoint stream.
std::uint64_t collect_episode_seed(std::uint64_t seed, const std::string& task, int attempt);

// Throws std::runtime_error if a task cannot be loaded or does not reach per_task successes within
// max_attempts_per_task. on_task_done is called as each task finishes (serialised, in completion order).
Dataset collect_demonstrations(const CollectOptions& opt, std::vector<CollectSummary>* summaries,
                               const std::function<void(const CollectSummary&)>& on_task_done = {});

}  // namespace tdgr
