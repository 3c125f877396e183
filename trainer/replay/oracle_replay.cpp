#include "trainer/replay/oracle_replay.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "tdgr/rng.hpp"
#include "tdgr/task.hpp"

namespace tdgr {

nn::Matrix<float> oracle_replay_inputs(const Dataset& ds, const std::vector<Stage>& stages, int stage,
                                       const std::vector<int>& tasks, long long share, std::uint64_t seed) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  std::vector<int> picked;  // trajectory indices, in replay order
  long long rows = 0;
  for (int k : tasks) {
    std::vector<int> pool;
    for (int s = 0; s < stage; ++s)
      for (int t : stages[static_cast<size_t>(s)].trajectories)
        if (task_index[static_cast<size_t>(t)] == k) pool.push_back(t);
    if (pool.empty())
      throw std::runtime_error("--replay oracle: task " + std::to_string(k) +
                               " has no stored trajectory in the stages before stage " +
                               std::to_string(stage));
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(k)));
    for (size_t i = pool.size() - 1; i > 0; --i)  // Fisher-Yates
      std::swap(pool[i], pool[rng.next_u64() % (i + 1)]);
    long long have = 0;
    for (size_t i = 0; have < share; i = (i + 1) % pool.size()) {
      picked.push_back(pool[i]);
      have += ds.trajectories[static_cast<size_t>(pool[i])].length;
    }
    rows += have;
  }
  nn::Matrix<float> inputs;
  inputs.setZero(rows, kInputDim);
  Eigen::Index row = 0;
  for (int t : picked) {
    const Trajectory& tr = ds.trajectories[static_cast<size_t>(t)];
    for (int f = 0; f < tr.length; ++f, ++row) {
      for (int c = 0; c < kObsDim; ++c)
        inputs(row, c) = tr.observations[static_cast<size_t>(f) * kObsDim + c];
      inputs(row, kObsDim + task_index[static_cast<size_t>(t)]) = 1.0f;
    }
  }
  return inputs;
}

}  // namespace tdgr
