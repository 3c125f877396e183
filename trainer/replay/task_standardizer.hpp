#pragma once
// Per-task, per-channel standardisation of generator windows: z = (x - mean[task][c]) / scale[task][c],
// scale = max(sd, floor), fitted once, from the real states of a task when the generator first sees it
// (later stages, CW20's second pass included, keep the first fit, so what the generator learnt stays
// in the same coordinates). Nothing of the data is kept but these 2 x 39 numbers a task.
//
// Why: CW10's states move within a few centimetres around task-specific means, and the per-episode
// offsets that contact-rich tasks hinge on (object and goal positions varying by 0.015-0.06) are tiny
// next to the unit noise of the diffusion process. Unstandardised, the small U-net learns the
// conditional mean window and its replay collapses to one trajectory a task (issue 15: spread of
// generated over real states 0.00 after 4 k steps on push-wall). Standardised, every channel that
// varies carries unit spread, and so does its per-episode variation.
//
// The floor keeps channels that never vary in a task (the second object of one-object tasks, fixed
// quaternions) from amplifying float noise: their standardised value is 0, their decoded value the
// mean.
#include <array>
#include <vector>

#include "tdgr/task.hpp"
#include "trainer/dataset.hpp"
#include "trainer/nn/tensor.hpp"
#include "trainer/replay/windows.hpp"

namespace tdgr {

class TaskStandardizer {
 public:
  static constexpr float kScaleFloor = 0.01f;

  bool fitted(int task) const { return scale_(task, 0) > 0; }
  // Fits every task of these trajectories that is not fitted yet, from all their states.
  void fit_new_tasks(const Dataset& ds, const std::vector<int>& trajectories);
  // In place, row by row with each row's task; every row's task must be fitted.
  void encode(WindowSet& w) const;
  // One window of `task`, channel-major (39 * horizon numbers), in place: the arithmetic encode does.
  void encode_window(float* x, int task, int horizon) const;
  void decode(WindowSet& w) const;

  // 10 x 39: row = task (0 = not fitted), for checkpoints and the exported generator.
  const nn::Matrix<float>& mean() const { return mean_; }
  const nn::Matrix<float>& scale() const { return scale_; }
  // Throws std::runtime_error naming `where` for a shape or value that cannot be a fit.
  void set(const nn::Matrix<float>& mean, const nn::Matrix<float>& scale, const std::string& where);

  TaskStandardizer();

 private:
  void check_task(int task, const char* what) const;
  void check_row_tasks(const WindowSet& w, const char* what) const;
  nn::Matrix<float> mean_, scale_;
};

}  // namespace tdgr
