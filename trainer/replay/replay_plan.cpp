#include "trainer/replay/replay_plan.hpp"

#include <stdexcept>

namespace tdgr {

long long ReplayPlan::states() const {
  long long n = 0;
  for (const WindowSlot& w : slots) n += w.upto - w.from;
  return n;
}

ReplayPlan plan_replay(const WindowGenerator& gen, const std::vector<int>& replayed, long long share) {
  return plan_replay(
      gen.horizon(), gen.time_conditioned(), [&gen](int k) { return gen.max_length(k); }, replayed, share);
}

ReplayPlan plan_replay(int H, bool time_conditioned, const std::function<int(int)>& max_length,
                       const std::vector<int>& replayed, long long share) {
  ReplayPlan plan;
  for (int k : replayed) {
    if (time_conditioned) {
      const int L = max_length(k);
      const std::vector<WindowSlot> traj = trajectory_windows(L, H);
      for (long long m = 0; m < (share + L - 1) / L; ++m)
        for (const WindowSlot& w : traj) {
          plan.tasks.push_back(k);
          plan.starts.push_back(w.start);
          plan.slots.push_back(w);
        }
    } else {
      for (long long m = 0; m < (share + H - 1) / H; ++m) {
        plan.tasks.push_back(k);
        plan.slots.push_back(WindowSlot{0, 0, H});
      }
    }
  }
  return plan;
}

nn::Matrix<float> planned_inputs(const WindowSet& generated, const ReplayPlan& plan) {
  nn::Matrix<float> inputs(plan.states(), kInputDim);
  write_planned_inputs(generated, plan, inputs, 0);
  return inputs;
}

void write_planned_inputs(const WindowSet& generated, const ReplayPlan& plan, nn::Matrix<float>& inputs,
                          Eigen::Index row) {
  if (generated.size() != static_cast<Eigen::Index>(plan.slots.size()))
    throw std::logic_error("planned_inputs: the window set does not match the plan");
  if (inputs.cols() != kInputDim || row < 0 || row + plan.states() > inputs.rows())
    throw std::logic_error("planned_inputs: the plan's rows do not fit the input matrix");
  for (size_t i = 0; i < plan.slots.size(); ++i) {
    const WindowSlot& w = plan.slots[i];
    window_frames_to_inputs(generated, static_cast<Eigen::Index>(i), w.from, w.upto, inputs, row);
    row += w.upto - w.from;
  }
}

}  // namespace tdgr
