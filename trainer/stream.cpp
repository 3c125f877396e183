#include "trainer/stream.hpp"

#include <cmath>
#include <stdexcept>

#include "tdgr/task_registry.hpp"

namespace tdgr {

std::vector<int> trajectory_task_indices(const Dataset& ds) {
  std::vector<int> out;
  out.reserve(ds.trajectories.size());
  for (const Trajectory& t : ds.trajectories) {
    const TaskEntry* e = find_task(t.task);
    if (!e) throw std::runtime_error("dataset: unknown task '" + t.task + "'; valid tasks: " + task_names());
    out.push_back(e->info.index);
  }
  return out;
}

namespace {
std::vector<std::vector<int>> by_task(const Dataset& ds) {
  const std::vector<int> index = trajectory_task_indices(ds);
  std::vector<std::vector<int>> per(kNumTasks);
  for (size_t i = 0; i < index.size(); ++i) per[index[i]].push_back(static_cast<int>(i));
  for (int k = 0; k < kNumTasks; ++k)
    if (per[k].empty())
      throw std::runtime_error(std::string("dataset: no demonstrations of ") + task_entry(k).info.name +
                               "; every CW10 task is needed");
  return per;
}
}  // namespace

std::vector<Stage> make_stream(Benchmark benchmark, const Dataset& ds) {
  const auto per = by_task(ds);
  std::vector<Stage> stages;
  if (benchmark == Benchmark::CW10 || benchmark == Benchmark::CW20) {
    const int passes = benchmark == Benchmark::CW20 ? 2 : 1;
    for (int p = 0; p < passes; ++p)
      for (int k = 0; k < kNumTasks; ++k) stages.push_back({task_entry(k).info.name, per[k], k, p});
    return stages;
  }
  if (benchmark == Benchmark::BB10) {
    stages.resize(kNumTasks);
    for (int b = 0; b < kNumTasks; ++b) stages[b].name = "bucket-" + std::to_string(b);
    for (int k = 0; k < kNumTasks; ++k) {
      const int n = static_cast<int>(per[k].size());
      for (int j = 0; j < n; ++j) {
        int bucket;
        if (k == 0) {
          bucket = j < n / 2 ? 0 : 1;
        } else if (k == kNumTasks - 1) {
          bucket = j < n / 2 ? k - 1 : k;
        } else {
          const int first = static_cast<int>(std::lround(0.33 * n)),
                    second = static_cast<int>(std::lround(0.66 * n));
          bucket = j < first ? k - 1 : (j < second ? k : k + 1);
        }
        stages[bucket].trajectories.push_back(per[k][j]);
      }
    }
    return stages;
  }
  throw std::logic_error("make_stream: a benchmark without a stream");
}

std::vector<Stage> make_multitask_stream(const Dataset& ds) {
  const auto per = by_task(ds);
  Stage all{"all-tasks", {}, -1, 0};
  for (const auto& v : per) all.trajectories.insert(all.trajectories.end(), v.begin(), v.end());
  return {all};
}

}  // namespace tdgr
