#pragma once
// Reference expert figures, for printing side by side with ours:
//  - cw10-tasks.md §4: the t-DGR dataset's mean episode length (min-max) and Meta-World's own no-noise
//    expert success;
//  - issue 20's measurement of Meta-World v2's original scenes on MuJoCo 2.2 (the same experts and phase
//    logic, 50 episodes a task): mean episode length, the manipulation phase after the grasp (steps) and
//    the grip reading (observation 3) with the object held; negative where it was not measured.
#include <string_view>

namespace tdgr {

struct ExpertReference {
  const char* task;
  double tdgr_mean_length;
  int tdgr_min_length, tdgr_max_length;
  double metaworld_success;
  double original_mean_length = -1;
  double original_phase_steps = -1;
  double original_held_grip = -1;
};

inline constexpr ExpertReference kExpertReference[] = {
    {"hammer", 65.5, 57, 80, 1.00, 67.2, -1, 0.509},
    {"push-wall", 82.3, 67, 96, 0.97, 81.8, 60, 0.49},
    {"faucet-close", 65.2, 61, 68, 1.00, 65.7},
    {"push-back", 80.9, 69, 99, 0.97, 81.0, 29.2},
    {"stick-pull", 105.6, 86, 188, 0.96, 101.3, 102, 0.383},
    {"handle-press-side", 40.8, 27, 51, 0.99},
    {"push", 63.1, 49, 78, 0.97, 63.9, 35.6},
    {"shelf-place", 91.8, 66, 113, 0.96, 91.5},
    {"window-close", 80.0, 77, 87, 0.98},
    {"peg-unplug-side", 117.0, 71, 170, 0.99},
};

inline const ExpertReference* find_expert_reference(std::string_view task) {
  for (const auto& r : kExpertReference)
    if (task == r.task) return &r;
  return nullptr;
}

}  // namespace tdgr
