#pragma once
// Keeps a generator's replay as varied as the task's data through every generation of self-training
// (`--replay-spread anchor`).
//
// Why: from its second stage on, the generator learns each earlier task from its own previous replay.
// A diffusion model's samples are a little less varied than what it was trained on (push-wall on the
// calibrated scenes: 0.75 of the data's within-timestep spread after its own stage), and through nine
// generations that factor compounds (0.75^8 = 0.10): the replay of the earliest tasks falls back to
// one trajectory a task, the collapse issue 15 fixed at the first replay (measured after the last
// stage: push-wall 0.03-0.14 of the data's spread on three seeds), and the tasks whose success hangs on
// per-episode offsets are forgotten in the last stages.
//
// What it does: when the generator first sees a task, the spread of the task's real states is fitted
// beside the standardisation (nothing of the data is kept but 2 x 39 numbers and a frame count a
// task): `within[c]`, the standard deviation over trajectories at the same trajectory timestep, pooled
// over the timesteps every trajectory has (0 .. frames - 1), and `pooled[c]`, over every state. A
// generated set is then rescaled, task by task and channel by channel: each window's deviation from the
// mean of the windows generated at the same (task, start) is multiplied by the ratio of the fitted
// spread to the set's own (within for a time-conditioned generator, measured over the same timesteps;
// pooled for one without trajectory time, whose windows share start 0), clamped to [1/4, 4]. The
// means, and so the replayed behaviour, are the generator's; only their variety is set back to the
// data's. Groups of one window, and channels the set does not vary, are left as they are.
#include <vector>

#include "tdgr/task.hpp"
#include "trainer/dataset.hpp"
#include "trainer/nn/tensor.hpp"
#include "trainer/replay/windows.hpp"

namespace tdgr {

class SpreadAnchor {
 public:
  static constexpr float kMaxGain = 4.0f;

  bool fitted(int task) const { return frames_(0, task) > 0; }
  // Fits every task of these trajectories that is not fitted yet, from all of their states.
  void fit_new_tasks(const Dataset& ds, const std::vector<int>& trajectories);
  // Rescales w's rows in place (raw state units), as above; rows of unfitted tasks are left alone.
  // time_conditioned: the rows' starts are trajectory timesteps.
  void apply(WindowSet& w, bool time_conditioned) const;
  // The factor apply() would give each channel of `task` in w (1 for a channel left alone): for tests
  // and the fidelity report.
  std::vector<float> gains(const WindowSet& w, int task, bool time_conditioned) const;

  // 10 x 39 spreads (0 for an unseen task) and 1 x 10 frame counts (0: unseen), for checkpoints.
  const nn::Matrix<float>& within() const { return within_; }
  const nn::Matrix<float>& pooled() const { return pooled_; }
  const nn::Matrix<float>& frames() const { return frames_; }
  // Throws std::runtime_error naming `where` for shapes or values that cannot be a fit.
  void set(const nn::Matrix<float>& within, const nn::Matrix<float>& pooled, const nn::Matrix<float>& frames,
           const std::string& where);

  SpreadAnchor();

 private:
  nn::Matrix<float> within_, pooled_, frames_;
};

}  // namespace tdgr
