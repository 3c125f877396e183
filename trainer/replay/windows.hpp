#pragma once
// Generator training data: windows of H consecutive states of a trajectory (t-DGR and DGR generate
// windows, not single states; tdgr-reference.md §1). A trajectory of length L gives the windows that
// start at j = 0 .. L - H. A trajectory shorter than H gives one window at j = 0, padded by repeating
// its last state (none in CW10's data, whose shortest demonstrations are about 30 steps).
//
// Layout: x row i is window i channel-major, x(i, c * H + h) = state c of frame h, the TemporalUnet's
// input layout; cond row i is the task one-hot; start[i] the window's first trajectory timestep.
#include <vector>

#include "trainer/dataset.hpp"
#include "trainer/nn/tensor.hpp"

namespace tdgr {

struct WindowSet {
  int horizon = 16;
  nn::Matrix<float> x;        // N x (39 * H)
  nn::Matrix<float> cond;     // N x 10
  std::vector<double> start;  // N
  std::vector<int> task;      // N, CW10 index
  Eigen::Index size() const { return x.rows(); }
  void resize(Eigen::Index n);  // keeps the first rows
};

// Every window of the chosen trajectories.
WindowSet make_windows(const Dataset& ds, const std::vector<int>& trajectories, int horizon);

// Appends b's rows to a (same horizon).
void append_windows(WindowSet& a, const WindowSet& b);

// A generator's training set without a stored copy of every real window: the real windows are read
// from their trajectories when a batch is drawn (stored, each frame would be held H times over: about
// 2.5 KB a real state at H = 16, the largest share of a stage's memory, and one that grows with the
// stage's data), followed by the rows of a stored (generated) set. Row i holds what row i of
// make_windows(ds, trajectories, H) with the stored set appended would hold.
class WindowSource {
 public:
  WindowSource(const Dataset& ds, const std::vector<int>& trajectories, int horizon);  // the real windows
  explicit WindowSource(const WindowSet& stored);  // stored rows only (not copied: must outlive this)
  // Appends a stored set's rows (not copied: it must outlive this; same horizon).
  void append(const WindowSet& stored);

  Eigen::Index size() const { return static_cast<Eigen::Index>(real_.size()) + stored_rows(); }
  int horizon() const { return horizon_; }
  int task(Eigen::Index i) const;
  double start(Eigen::Index i) const;
  // Row i's window, channel-major (39 * H numbers), into x.
  void copy_window(Eigen::Index i, float* x) const;

 private:
  struct RealWindow {
    int trajectory, start, task;
  };
  Eigen::Index stored_rows() const { return stored_ ? stored_->size() : 0; }

  const Dataset* ds_ = nullptr;
  int horizon_;
  std::vector<RealWindow> real_;
  const WindowSet* stored_ = nullptr;
};

// The rows of w whose task is `task`, at most `limit` of them, evenly spaced over the set (a fixed,
// reproducible probe set).
WindowSet select_task_windows(const WindowSet& w, int task, int limit);

// Frames [from, upto) of window row i as learner inputs (state and task one-hot, 49 numbers), written
// to rows [row, row + upto - from) of `inputs`.
void window_frames_to_inputs(const WindowSet& w, Eigen::Index i, int from, int upto,
                             nn::Matrix<float>& inputs, Eigen::Index row);

}  // namespace tdgr
