#include "trainer/replay/task_standardizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "trainer/stream.hpp"

namespace tdgr {

TaskStandardizer::TaskStandardizer() {
  mean_.setZero(kNumTasks, kObsDim);
  scale_.setZero(kNumTasks, kObsDim);
}

void TaskStandardizer::fit_new_tasks(const Dataset& ds, const std::vector<int>& trajectories) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  // Sums in double over every state of every trajectory of each unfitted task.
  std::array<std::vector<double>, kNumTasks> sum, sum_sq;
  std::array<double, kNumTasks> count{};
  for (int t : trajectories) {
    const int k = task_index[static_cast<size_t>(t)];
    if (fitted(k)) continue;
    if (sum[k].empty()) {
      sum[k].assign(kObsDim, 0.0);
      sum_sq[k].assign(kObsDim, 0.0);
    }
    const Trajectory& tr = ds.trajectories[static_cast<size_t>(t)];
    for (int f = 0; f < tr.length; ++f)
      for (int c = 0; c < kObsDim; ++c) {
        const double x = tr.observations[static_cast<size_t>(f) * kObsDim + c];
        sum[k][c] += x;
        sum_sq[k][c] += x * x;
      }
    count[k] += tr.length;
  }
  for (int k = 0; k < kNumTasks; ++k) {
    if (count[k] == 0) continue;
    for (int c = 0; c < kObsDim; ++c) {
      const double m = sum[k][c] / count[k];
      const double var = std::max(0.0, sum_sq[k][c] / count[k] - m * m);
      mean_(k, c) = static_cast<float>(m);
      scale_(k, c) = std::max(kScaleFloor, static_cast<float>(std::sqrt(var)));
    }
  }
}

void TaskStandardizer::check_task(int k, const char* what) const {
  if (k < 0 || k >= kNumTasks || !fitted(k))
    throw std::logic_error(std::string("TaskStandardizer::") + what + ": task " + std::to_string(k) +
                           " has no fitted standardisation");
}

void TaskStandardizer::check_row_tasks(const WindowSet& w, const char* what) const {
  for (int k : w.task) check_task(k, what);
}

void TaskStandardizer::encode(WindowSet& w) const {
  check_row_tasks(w, "encode");  // every row first: a set is encoded whole or not at all
  for (Eigen::Index i = 0; i < w.size(); ++i)
    encode_window(w.x.row(i).data(), w.task[static_cast<size_t>(i)], w.horizon);
}

void TaskStandardizer::encode_window(float* x, int task, int horizon) const {
  check_task(task, "encode");
  for (int c = 0; c < kObsDim; ++c) {
    const float m = mean_(task, c), inv = 1.0f / scale_(task, c);
    for (int h = 0; h < horizon; ++h) x[c * horizon + h] = (x[c * horizon + h] - m) * inv;
  }
}

void TaskStandardizer::decode(WindowSet& w) const {
  check_row_tasks(w, "decode");
  const int H = w.horizon;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    const int k = w.task[static_cast<size_t>(i)];
    for (int c = 0; c < kObsDim; ++c) {
      const float m = mean_(k, c), s = scale_(k, c);
      for (int h = 0; h < H; ++h) w.x(i, c * H + h) = w.x(i, c * H + h) * s + m;
    }
  }
}

void TaskStandardizer::set(const nn::Matrix<float>& mean, const nn::Matrix<float>& scale,
                           const std::string& where) {
  if (mean.rows() != kNumTasks || mean.cols() != kObsDim || scale.rows() != kNumTasks ||
      scale.cols() != kObsDim)
    throw std::runtime_error(where + ": standardisation: expected 10 x 39 means and scales");
  for (int k = 0; k < kNumTasks; ++k) {
    const bool row_fitted = scale(k, 0) > 0;
    for (int c = 0; c < kObsDim; ++c) {
      const bool ok = std::isfinite(mean(k, c)) && std::isfinite(scale(k, c)) &&
                      (row_fitted ? scale(k, c) >= kScaleFloor : scale(k, c) == 0);
      if (!ok)
        throw std::runtime_error(where + ": standardisation: task " + std::to_string(k) + ", channel " +
                                 std::to_string(c) + ": expected a finite mean and a scale of at least " +
                                 std::to_string(kScaleFloor) + " (0 for every channel of an unseen task)");
    }
  }
  mean_ = mean;
  scale_ = scale;
}

}  // namespace tdgr
