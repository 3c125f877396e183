#pragma once
// Reference expert figures of cw10-tasks.md §4: the t-DGR dataset's mean episode length (min-max) and
// Meta-World's own no-noise expert success, for printing side by side with ours.
#include <string_view>

namespace tdgr {

struct ExpertReference {
  const char* task;
  double tdgr_mean_length;
  int tdgr_min_length, tdgr_max_length;
  double metaworld_success;
};

inline constexpr ExpertReference kExpertReference[] = {
    {"hammer", 65.5, 57, 80, 1.00},       {"push-wall", 82.3, 67, 96, 0.97},
    {"faucet-close", 65.2, 61, 68, 1.00}, {"push-back", 80.9, 69, 99, 0.97},
    {"stick-pull", 105.6, 86, 188, 0.96}, {"handle-press-side", 40.8, 27, 51, 0.99},
    {"push", 63.1, 49, 78, 0.97},         {"shelf-place", 91.8, 66, 113, 0.96},
    {"window-close", 80.0, 77, 87, 0.98}, {"peg-unplug-side", 117.0, 71, 170, 0.99},
};

inline const ExpertReference* find_expert_reference(std::string_view task) {
  for (const auto& r : kExpertReference)
    if (task == r.task) return &r;
  return nullptr;
}

}  // namespace tdgr
