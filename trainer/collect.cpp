#include "trainer/collect.hpp"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <stdexcept>

#include "tdgr/control_loop.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/parallel.hpp"

namespace tdgr {

std::uint64_t collect_episode_seed(std::uint64_t seed, const std::string& task, int attempt) {
  return derive_seed(derive_seed(seed, "collect/" + task), static_cast<std::uint64_t>(attempt));
}

namespace {

struct TaskResult {
  std::vector<Trajectory> trajectories;
  CollectSummary summary;
};

void collect_task(const TaskEntry& entry, int task_index, const CollectOptions& opt, TaskResult* out) {
  const auto t0 = std::chrono::steady_clock::now();
  Status status;
  auto task = entry.create(entry.info, &status);
  if (!task) throw std::runtime_error(status.what());
  task->set_reset_obs(opt.reset_obs);
  ExpertController expert(entry.expert);
  EpisodeOptions eo;
  eo.max_steps = opt.max_steps;
  const int max_attempts = opt.max_attempts_per_task > 0 ? opt.max_attempts_per_task : 10 * opt.per_task;
  CollectSummary& s = out->summary;
  s.task = entry.info.name;
  s.min_length = opt.max_steps;
  long length_sum = 0;
  Trajectory traj;
  while (s.kept < opt.per_task) {
    if (s.attempts >= max_attempts)
      throw std::runtime_error(std::string(entry.info.name) + ": the expert succeeded only " +
                               std::to_string(s.kept) + " times in " + std::to_string(s.attempts) +
                               " attempts (needed " + std::to_string(opt.per_task) + ")");
    const std::uint64_t seed = collect_episode_seed(opt.seed, s.task, s.attempts);
    traj = Trajectory{};
    traj.task = s.task;
    traj.task_index = task_index;
    traj.seed = seed;
    traj.attempt = static_cast<std::uint32_t>(s.attempts - s.kept);
    const EpisodeResult r = run_episode(*task, expert, seed, eo, [&](const double* obs, const double* act) {
      for (int i = 0; i < kObsDim; ++i) traj.observations.push_back(static_cast<float>(obs[i]));
      for (int i = 0; i < kActionDim; ++i) {
        const double a = opt.clip_actions ? std::clamp(act[i], -1.0, 1.0) : act[i];
        traj.actions.push_back(static_cast<float>(a));
      }
    });
    ++s.attempts;
    if (!r.success || r.faults) continue;  // retried, as the reference does
    traj.length = r.steps;
    traj.success = true;
    const double* fin = task->observation();
    traj.final_observation.assign(fin, fin + kObsDim);
    ++s.kept;
    length_sum += r.steps;
    s.min_length = std::min(s.min_length, r.steps);
    s.max_length = std::max(s.max_length, r.steps);
    out->trajectories.push_back(std::move(traj));
  }
  s.mean_length = s.kept ? double(length_sum) / s.kept : 0.0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Dataset collect_demonstrations(const CollectOptions& opt, std::vector<CollectSummary>* summaries,
                               const std::function<void(const CollectSummary&)>& on_task_done) {
  std::vector<const TaskEntry*> entries;
  if (opt.tasks.empty()) {
    for (int i = 0; i < task_count(); ++i) entries.push_back(&task_entry(i));
  } else {
    for (const std::string& name : opt.tasks) {
      const TaskEntry* e = find_task(name);
      if (!e) throw std::runtime_error("unknown task '" + name + "'; valid tasks: " + task_names());
      entries.push_back(e);
    }
  }
  Dataset ds;
  ds.max_steps = static_cast<std::uint32_t>(opt.max_steps);
  ds.actions_clipped = opt.clip_actions;
  ds.reset_obs = opt.reset_obs;
  ds.seed = opt.seed;
  for (const TaskEntry* e : entries) ds.tasks.push_back(e->info.name);

  // Each task is an independent job with its own seeds, so the thread count cannot change the result.
  std::vector<TaskResult> results(entries.size());
  std::mutex progress;
  parallel_for(entries.size(), opt.threads, [&](size_t i, int) {
    collect_task(*entries[i], static_cast<int>(i), opt, &results[i]);
    std::lock_guard<std::mutex> lock(progress);
    if (on_task_done) on_task_done(results[i].summary);
  });

  for (TaskResult& r : results) {
    if (summaries) summaries->push_back(r.summary);
    for (Trajectory& t : r.trajectories) ds.trajectories.push_back(std::move(t));
  }
  return ds;
}

}  // namespace tdgr
