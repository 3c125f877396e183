#include "trainer/replay/replay_budget.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tdgr {

long long replay_samples(double ratio, long long real) {
  if (!(ratio > 0 && ratio < 1)) throw std::invalid_argument("replay ratio must lie in (0, 1)");
  // The small epsilon keeps an exact product such as 0.9 * 10 / 0.1 from rounding up to 91.
  return static_cast<long long>(std::ceil(ratio * static_cast<double>(real) / (1.0 - ratio) - 1e-9));
}

long long replay_samples_per_task(double ratio, long long real, int tasks) {
  if (tasks <= 0) return 0;
  const long long n = replay_samples(ratio, real);
  return (n + tasks - 1) / tasks;
}

std::vector<WindowSlot> trajectory_windows(int length, int horizon) {
  if (length <= 0 || horizon <= 0) throw std::invalid_argument("trajectory_windows: sizes must be positive");
  std::vector<WindowSlot> slots;
  int covered = 0;
  for (int s = 0; covered < length; s += horizon) {
    WindowSlot w;
    w.start = std::min(s, std::max(0, length - horizon));
    w.from = covered - w.start;
    w.upto = std::min(horizon, length - w.start);
    covered = w.start + w.upto;
    slots.push_back(w);
  }
  return slots;
}

}  // namespace tdgr
