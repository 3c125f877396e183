#include "trainer/samples.hpp"

#include <stdexcept>

#include "tdgr/task.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

SampleSet make_samples(const Dataset& ds, const std::vector<int>& trajectories) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  Eigen::Index n = 0;
  for (int t : trajectories) n += ds.trajectories[t].length;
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
