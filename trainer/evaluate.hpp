#pragma once
// Success rate of a policy per task over fresh seeded episodes (at most max_steps steps, success at the
// first successful step), spread over threads. Each episode's seed depends only on (seed, task,
// episode), and results are gathered by index, so the numbers do not depend on scheduling or threads.
#include <cstdint>
#include <memory>
#include <vector>

#include "tdgr/mlp.hpp"
#include "tdgr/task.hpp"

namespace tdgr {

struct EvalOptions {
  int episodes = 100;
  int max_steps = 200;
  std::uint64_t seed = 1;
  int threads = 2;
  // the first observation's previous frame (tdgr/task.hpp); metaworld runs each task's episodes in order
  // on one task object, from a construction-time frame, so that the result does not depend on threads
  ResetObs reset_obs = ResetObs::fresh;
  // PackNet (a policy with owner masks): each CW10 task's owner limit (tdgr/mlp.hpp); empty: every
  // owned weight for every task.
  std::vector<int> owner_limit;
};

struct TaskEval {
  int task_index = 0;
  int successes = 0;
  int episodes = 0;
  long steps = 0;
  double rate() const { return episodes ? double(successes) / episodes : 0.0; }
};

std::uint64_t eval_episode_seed(std::uint64_t seed, int task_index, int episode);

// Keeps one set of task scenes per thread so repeated evaluations do not reload them.
class Evaluator {
 public:
  explicit Evaluator(int threads);
  ~Evaluator();
  // task_indices in CW10 order (registry indices). Throws std::runtime_error if a task fails to load.
  std::vector<TaskEval> evaluate(const MlpView& policy, const std::vector<int>& task_indices,
                                 const EvalOptions& opt);

 private:
  struct Worker;
  std::vector<std::unique_ptr<Worker>> workers_;
};

}  // namespace tdgr
