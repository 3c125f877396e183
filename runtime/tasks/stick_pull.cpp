// PLACEHOLDER: replaced by the real task (scene, placement, observation, success, expert).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

std::unique_ptr<Task> create_stick_pull(const TaskInfo& info, Status* status) {
  *status = Status::error(StatusCode::not_found, "%s: not implemented yet", info.name);
  return nullptr;
}

void stick_pull_expert(const double*, double a[kActionDim]) {
  for (int i = 0; i < kActionDim; ++i) a[i] = 0;
}

}  // namespace tdgr
