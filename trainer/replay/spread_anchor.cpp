#include "trainer/replay/spread_anchor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "trainer/stream.hpp"

namespace tdgr {

namespace {

// The rows of `task` in w, grouped by start (time-conditioned) or all in one group.
std::vector<std::vector<Eigen::Index>> task_groups(const WindowSet& w, int task, bool time_conditioned) {
  std::map<double, std::vector<Eigen::Index>> by_start;
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (w.task[static_cast<size_t>(i)] == task)
      by_start[time_conditioned ? w.start[static_cast<size_t>(i)] : 0.0].push_back(i);
  std::vector<std::vector<Eigen::Index>> groups;
  for (auto& [start, rows] : by_start)
    if (rows.size() >= 2) groups.push_back(std::move(rows));
  return groups;
}

// Mean over the group's rows of column `col` of w.x.
double group_mean(const WindowSet& w, const std::vector<Eigen::Index>& rows, Eigen::Index col) {
  double m = 0;
  for (Eigen::Index i : rows) m += w.x(i, col);
  return m / static_cast<double>(rows.size());
}

}  // namespace

SpreadAnchor::SpreadAnchor() {
  within_.setZero(kNumTasks, kObsDim);
  pooled_.setZero(kNumTasks, kObsDim);
  frames_.setZero(1, kNumTasks);
}

void SpreadAnchor::fit_new_tasks(const Dataset& ds, const std::vector<int>& trajectories) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  std::array<std::vector<const Trajectory*>, kNumTasks> of_task;
  for (int t : trajectories) {
    const int k = task_index[static_cast<size_t>(t)];
    if (!fitted(k)) of_task[k].push_back(&ds.trajectories[static_cast<size_t>(t)]);
  }
  for (int k = 0; k < kNumTasks; ++k) {
    const std::vector<const Trajectory*>& trs = of_task[k];
    if (trs.size() < 2) continue;  // no within-timestep spread from one trajectory: fitted when seen again
    int frames = trs[0]->length;
    for (const Trajectory* tr : trs) frames = std::min(frames, tr->length);
    if (frames < 1) continue;
    const double n = static_cast<double>(trs.size());
    for (int c = 0; c < kObsDim; ++c) {
      double within_ss = 0, sum = 0, sum_sq = 0, count = 0;
      for (int f = 0; f < frames; ++f) {
        double m = 0;
        for (const Trajectory* tr : trs) m += tr->observations[static_cast<size_t>(f) * kObsDim + c];
        m /= n;
        for (const Trajectory* tr : trs) {
          const double d = tr->observations[static_cast<size_t>(f) * kObsDim + c] - m;
          within_ss += d * d;
        }
      }
      for (const Trajectory* tr : trs)
        for (int f = 0; f < tr->length; ++f) {
          const double x = tr->observations[static_cast<size_t>(f) * kObsDim + c];
          sum += x;
          sum_sq += x * x;
          count += 1;
        }
      const double mean = sum / count;
      within_(k, c) = static_cast<float>(std::sqrt(within_ss / (frames * (n - 1))));
      pooled_(k, c) = static_cast<float>(std::sqrt(std::max(0.0, sum_sq / count - mean * mean)));
    }
    frames_(0, k) = static_cast<float>(frames);
  }
}

std::vector<float> SpreadAnchor::gains(const WindowSet& w, int task, bool time_conditioned) const {
  std::vector<float> gain(kObsDim, 1.0f);
  if (task < 0 || task >= kNumTasks || !fitted(task)) return gain;
  const int H = w.horizon;
  const double frames = frames_(0, task);
  const auto groups = task_groups(w, task, time_conditioned);
  for (int c = 0; c < kObsDim; ++c) {
    double ss = 0, dof = 0;
    for (const std::vector<Eigen::Index>& rows : groups) {
      const double start = time_conditioned ? w.start[static_cast<size_t>(rows[0])] : 0.0;
      for (int h = 0; h < H; ++h) {
        if (time_conditioned && start + h >= frames) break;  // the timesteps the fit saw
        const Eigen::Index col = static_cast<Eigen::Index>(c) * H + h;
        const double m = group_mean(w, rows, col);
        for (Eigen::Index i : rows) ss += (w.x(i, col) - m) * (w.x(i, col) - m);
        dof += static_cast<double>(rows.size() - 1);
      }
    }
    const double spread = dof > 0 ? std::sqrt(ss / dof) : 0.0;
    if (spread < 1e-9) continue;  // nothing to rescale
    const double target = time_conditioned ? within_(task, c) : pooled_(task, c);
    gain[c] = static_cast<float>(std::clamp(target / spread, 1.0 / kMaxGain, static_cast<double>(kMaxGain)));
  }
  return gain;
}

void SpreadAnchor::apply(WindowSet& w, bool time_conditioned) const {
  const int H = w.horizon;
  for (int k = 0; k < kNumTasks; ++k) {
    if (!fitted(k)) continue;
    const std::vector<float> gain = gains(w, k, time_conditioned);
    for (const std::vector<Eigen::Index>& rows : task_groups(w, k, time_conditioned))
      for (int c = 0; c < kObsDim; ++c) {
        if (gain[c] == 1.0f) continue;
        for (int h = 0; h < H; ++h) {
          const Eigen::Index col = static_cast<Eigen::Index>(c) * H + h;
          const double m = group_mean(w, rows, col);
          for (Eigen::Index i : rows) w.x(i, col) = static_cast<float>(m + gain[c] * (w.x(i, col) - m));
        }
      }
  }
}

void SpreadAnchor::set(const nn::Matrix<float>& within, const nn::Matrix<float>& pooled,
                       const nn::Matrix<float>& frames, const std::string& where) {
  if (within.rows() != kNumTasks || within.cols() != kObsDim || pooled.rows() != kNumTasks ||
      pooled.cols() != kObsDim || frames.rows() != 1 || frames.cols() != kNumTasks)
    throw std::runtime_error(where + ": spread anchor: expected 10 x 39 spreads and 1 x 10 frame counts");
  for (int k = 0; k < kNumTasks; ++k) {
    const float f = frames(0, k);
    if (!(f >= 0) || f != std::floor(f))
      throw std::runtime_error(where + ": spread anchor: task " + std::to_string(k) +
                               ": expected a whole, non-negative frame count");
    for (int c = 0; c < kObsDim; ++c) {
      const bool ok = std::isfinite(within(k, c)) && std::isfinite(pooled(k, c)) && within(k, c) >= 0 &&
                      pooled(k, c) >= 0 && (f > 0 || (within(k, c) == 0 && pooled(k, c) == 0));
      if (!ok)
        throw std::runtime_error(where + ": spread anchor: task " + std::to_string(k) + ", channel " +
                                 std::to_string(c) +
                                 ": expected finite, non-negative spreads (0 for a task not fitted)");
    }
  }
  within_ = within;
  pooled_ = pooled;
  frames_ = frames;
}

}  // namespace tdgr
