#include "trainer/samples.hpp"

#include <stdexcept>

#include "tdgr/task.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

Eigen::Index count_samples(const Dataset& ds, const std::vector<int>& trajectories) {
  Eigen::Index n = 0;
  for (int t : trajectories) n += ds.trajectories[t].length;
  return n;
}

SampleSet make_samples(const Dataset& ds, const std::vector<int>& trajectories, Eigen::Index extra_rows) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  const Eigen::Index n = count_samples(ds, trajectories) + extra_rows;
  SampleSet s;
  s.inputs.setZero(n, kInputDim);
  s.targets.setZero(n, kActionDim);
  Eigen::Index row = 0;
  for (int t : trajectories) {
    const Trajectory& tr = ds.trajectories[t];
    for (int k = 0; k < tr.length; ++k, ++row) {
      for (int i = 0; i < kObsDim; ++i) s.inputs(row, i) = tr.observations[size_t(k) * kObsDim + i];
      s.inputs(row, kObsDim + task_index[t]) = 1.0f;
      for (int i = 0; i < kActionDim; ++i) s.targets(row, i) = tr.actions[size_t(k) * kActionDim + i];
    }
  }
  return s;
}

void append_samples(SampleSet& a, const SampleSet& b) {
  const Eigen::Index n = a.size();
  if (n == 0) {
    a = b;
    return;
  }
  if (a.inputs.cols() != b.inputs.cols() || a.targets.cols() != b.targets.cols())
    throw std::invalid_argument("append_samples: the sets' widths differ");
  a.inputs.conservativeResize(n + b.size(), a.inputs.cols());
  a.targets.conservativeResize(n + b.size(), a.targets.cols());
  a.inputs.bottomRows(b.size()) = b.inputs;
  a.targets.bottomRows(b.size()) = b.targets;
}

}  // namespace tdgr
