#include "trainer/expert_phases.hpp"

#include "tdgr/task.hpp"

namespace tdgr {

std::vector<TaskPhases> task_phases(const Dataset& ds) {
  std::vector<TaskPhases> rows(ds.tasks.size());
  std::vector<double> length_sum(rows.size(), 0), phase_sum(rows.size(), 0), grip_sum(rows.size(), 0);
  std::vector<int> grip_n(rows.size(), 0);
  for (size_t i = 0; i < rows.size(); ++i) rows[i].task = ds.tasks[i];
  for (const Trajectory& t : ds.trajectories) {
    const size_t k = static_cast<size_t>(t.task_index);
    if (k >= rows.size()) continue;
    TaskPhases& r = rows[k];
    ++r.demonstrations;
    length_sum[k] += t.length;
    int grasp = -1;
    for (int s = 0; s < t.length && grasp < 0; ++s)
      if (t.actions[static_cast<size_t>(s) * kActionDim + 3] > 0) grasp = s;
    if (grasp <= 0) continue;  // never closed, or closed from the start: a hand that presses, no grasp
    ++r.grasped;
    phase_sum[k] += t.length - grasp;
    double grip = 0;
    int n = 0;
    for (int s = grasp + kGripSettleSteps; s < t.length; ++s, ++n)
      grip += t.observations[static_cast<size_t>(s) * kObsDim + 3];
    if (n > 0) {
      grip_sum[k] += grip / n;
      ++grip_n[k];
    }
  }
  for (size_t k = 0; k < rows.size(); ++k) {
    TaskPhases& r = rows[k];
    if (r.demonstrations) r.mean_length = length_sum[k] / r.demonstrations;
    if (r.grasped) r.mean_phase_steps = phase_sum[k] / r.grasped;
    if (grip_n[k]) r.mean_held_grip = grip_sum[k] / grip_n[k];
  }
  return rows;
}

}  // namespace tdgr
