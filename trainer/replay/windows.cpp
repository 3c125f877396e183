#include "trainer/replay/windows.hpp"

#include <algorithm>
#include <stdexcept>

#include "tdgr/task.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

void WindowSet::resize(Eigen::Index n) {
  x.conservativeResize(n, static_cast<Eigen::Index>(kObsDim) * horizon);
  cond.conservativeResize(n, kNumTasks);
  start.resize(static_cast<size_t>(n));
  task.resize(static_cast<size_t>(n));
}

WindowSet make_windows(const Dataset& ds, const std::vector<int>& trajectories, int horizon) {
  if (horizon < 1) throw std::invalid_argument("make_windows: horizon must be positive");
  const std::vector<int> task_index = trajectory_task_indices(ds);
  Eigen::Index n = 0;
  for (int t : trajectories) n += std::max(1, ds.trajectories[t].length - horizon + 1);
  WindowSet w;
  w.horizon = horizon;
  w.x.resize(n, static_cast<Eigen::Index>(kObsDim) * horizon);
  w.cond.setZero(n, kNumTasks);
  w.start.resize(static_cast<size_t>(n));
  w.task.resize(static_cast<size_t>(n));
  Eigen::Index row = 0;
  for (int t : trajectories) {
    const Trajectory& tr = ds.trajectories[t];
    if (tr.length < 1)
      throw std::runtime_error("make_windows: trajectory " + std::to_string(t) + " is empty");
    const int windows = std::max(1, tr.length - horizon + 1);
    for (int j = 0; j < windows; ++j, ++row) {
      for (int h = 0; h < horizon; ++h) {
        const int frame = std::min(j + h, tr.length - 1);
        for (int c = 0; c < kObsDim; ++c)
          w.x(row, c * horizon + h) = tr.observations[static_cast<size_t>(frame) * kObsDim + c];
      }
      w.cond(row, task_index[t]) = 1.0f;
      w.start[row] = j;
      w.task[row] = task_index[t];
    }
  }
  return w;
}

void append_windows(WindowSet& a, const WindowSet& b) {
  if (a.horizon != b.horizon && a.size() > 0) throw std::invalid_argument("append_windows: horizons differ");
  if (a.size() == 0) a.horizon = b.horizon;
  const Eigen::Index n = a.size();
  a.resize(n + b.size());
  a.x.bottomRows(b.size()) = b.x;
  a.cond.bottomRows(b.size()) = b.cond;
  std::copy(b.start.begin(), b.start.end(), a.start.begin() + n);
  std::copy(b.task.begin(), b.task.end(), a.task.begin() + n);
}

WindowSource::WindowSource(const Dataset& ds, const std::vector<int>& trajectories, int horizon)
    : ds_(&ds), horizon_(horizon) {
  if (horizon < 1) throw std::invalid_argument("WindowSource: horizon must be positive");
  const std::vector<int> task_index = trajectory_task_indices(ds);
  for (int t : trajectories) {
    if (ds.trajectories[t].length < 1)
      throw std::runtime_error("WindowSource: trajectory " + std::to_string(t) + " is empty");
    const int windows = std::max(1, ds.trajectories[t].length - horizon + 1);
    for (int j = 0; j < windows; ++j) real_.push_back({t, j, task_index[t]});
  }
}

WindowSource::WindowSource(const WindowSet& stored) : horizon_(stored.horizon), stored_(&stored) {}

void WindowSource::append(const WindowSet& stored) {
  if (stored_) throw std::logic_error("WindowSource: one stored set at most");
  if (stored.size() > 0 && stored.horizon != horizon_)
    throw std::invalid_argument("WindowSource::append: horizons differ");
  stored_ = &stored;
}

int WindowSource::task(Eigen::Index i) const {
  const Eigen::Index n = static_cast<Eigen::Index>(real_.size());
  return i < n ? real_[static_cast<size_t>(i)].task : stored_->task[static_cast<size_t>(i - n)];
}

double WindowSource::start(Eigen::Index i) const {
  const Eigen::Index n = static_cast<Eigen::Index>(real_.size());
  return i < n ? real_[static_cast<size_t>(i)].start : stored_->start[static_cast<size_t>(i - n)];
}

void WindowSource::copy_window(Eigen::Index i, float* x) const {
  const Eigen::Index n = static_cast<Eigen::Index>(real_.size());
  const int H = horizon_;
  if (i >= n) {
    const float* row = stored_->x.row(i - n).data();
    std::copy(row, row + static_cast<Eigen::Index>(kObsDim) * H, x);
    return;
  }
  const RealWindow& w = real_[static_cast<size_t>(i)];
  const Trajectory& tr = ds_->trajectories[static_cast<size_t>(w.trajectory)];
  for (int h = 0; h < H; ++h) {  // the frames make_windows takes, the last repeated past the end
    const float* frame =
        &tr.observations[static_cast<size_t>(std::min(w.start + h, tr.length - 1)) * kObsDim];
    for (int c = 0; c < kObsDim; ++c) x[c * H + h] = frame[c];
  }
}

WindowSet select_task_windows(const WindowSet& w, int task, int limit) {
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < w.size(); ++i)
    if (w.task[i] == task) rows.push_back(i);
  std::vector<Eigen::Index> pick;
  if (static_cast<int>(rows.size()) <= limit) {
    pick = rows;
  } else {
    for (int k = 0; k < limit; ++k) pick.push_back(rows[static_cast<size_t>(k) * rows.size() / limit]);
  }
  WindowSet s;
  s.horizon = w.horizon;
  s.resize(static_cast<Eigen::Index>(pick.size()));
  for (size_t k = 0; k < pick.size(); ++k) {
    s.x.row(k) = w.x.row(pick[k]);
    s.cond.row(k) = w.cond.row(pick[k]);
    s.start[k] = w.start[pick[k]];
    s.task[k] = w.task[pick[k]];
  }
  return s;
}

void window_frames_to_inputs(const WindowSet& w, Eigen::Index i, int from, int upto,
                             nn::Matrix<float>& inputs, Eigen::Index row) {
  const int H = w.horizon;
  for (int h = from; h < upto; ++h, ++row) {
    for (int c = 0; c < kObsDim; ++c) inputs(row, c) = w.x(i, c * H + h);
    for (int k = 0; k < kNumTasks; ++k) inputs(row, kObsDim + k) = w.cond(i, k);
  }
}

}  // namespace tdgr
