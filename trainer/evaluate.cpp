#include "trainer/evaluate.hpp"

#include <stdexcept>

#include "tdgr/control_loop.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/parallel.hpp"

namespace tdgr {

std::uint64_t eval_episode_seed(std::uint64_t seed, int task_index, int episode) {
  const std::uint64_t task_seed =
      derive_seed(derive_seed(seed, "eval"), std::string(task_entry(task_index).info.name));
  return derive_seed(task_seed, static_cast<std::uint64_t>(episode));
}

struct Evaluator::Worker {
  std::unique_ptr<Task> tasks[kNumTasks];
  std::vector<float> scratch;

  Task& task(int index) {
    if (!tasks[index]) {
      const TaskEntry& e = task_entry(index);
      Status s;
      tasks[index] = e.create(e.info, &s);
      if (!tasks[index]) throw std::runtime_error(s.what());
    }
    return *tasks[index];
  }
};

Evaluator::Evaluator(int threads) {
  for (int i = 0; i < std::max(1, threads); ++i) workers_.push_back(std::make_unique<Worker>());
}
Evaluator::~Evaluator() = default;

std::vector<TaskEval> Evaluator::evaluate(const MlpView& policy, const std::vector<int>& task_indices,
                                          const EvalOptions& opt) {
  struct Item {
    bool success = false;
    int steps = 0;
  };
  const size_t per_task = static_cast<size_t>(opt.episodes);
  std::vector<Item> items(task_indices.size() * per_task);
  for (auto& w : workers_) w->scratch.resize(policy.scratch_floats());
  EpisodeOptions eo;
  eo.max_steps = opt.max_steps;
  // Episode i of a task: its seed, on worker w's object of that task.
  auto run = [&](size_t i, int w) {
    Worker& worker = *workers_[static_cast<size_t>(w)];
    const int task_index = task_indices[i / per_task];
    const int owner_limit =
        opt.owner_limit.empty() ? kEveryOwner : opt.owner_limit[static_cast<size_t>(task_index)];
    PolicyController controller(policy, worker.scratch.data(), owner_limit);
    const int episode = static_cast<int>(i % per_task);
    Task& task = worker.task(task_index);
    task.set_reset_obs(opt.reset_obs);
    if (opt.reset_obs == ResetObs::metaworld && episode == 0) task.forget_previous_episode();
    const EpisodeResult r =
        run_episode(task, controller, eval_episode_seed(opt.seed, task_index, episode), eo);
    items[i] = {r.success, r.steps};
  };
  if (opt.reset_obs == ResetObs::fresh) {
    // An episode depends only on its task and seed: run_episode resets the worker's task from the seed.
    parallel_for(items.size(), static_cast<int>(workers_.size()), run);
  } else {
    // An episode's first observation holds the last frame of the one before it: a task's episodes run
    // in order on one object, from a construction-time frame (tasks in parallel).
    parallel_for(task_indices.size(), static_cast<int>(workers_.size()), [&](size_t t, int w) {
      for (size_t e = 0; e < per_task; ++e) run(t * per_task + e, w);
    });
  }

  std::vector<TaskEval> out(task_indices.size());
  for (size_t t = 0; t < task_indices.size(); ++t) {
    out[t].task_index = task_indices[t];
    out[t].episodes = opt.episodes;
    for (size_t e = 0; e < per_task; ++e) {
      const Item& it = items[t * per_task + e];
      out[t].successes += it.success;
      out[t].steps += it.steps;
    }
  }
  return out;
}

}  // namespace tdgr
