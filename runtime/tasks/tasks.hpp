#pragma once
// Factories and experts of the ten tasks, one file each under runtime/tasks/.
#include <memory>

#include "runtime/expert.hpp"
#include "runtime/task.hpp"

namespace tdgr {

#define TDGR_DECLARE_TASK(id)                                              \
  std::unique_ptr<Task> create_##id(const TaskInfo& info, Status* status); \
  void id##_expert(const double obs[kObsDim], double action[kActionDim]);

TDGR_DECLARE_TASK(hammer)
TDGR_DECLARE_TASK(push_wall)
TDGR_DECLARE_TASK(faucet_close)
TDGR_DECLARE_TASK(push_back)
TDGR_DECLARE_TASK(stick_pull)
TDGR_DECLARE_TASK(handle_press_side)
TDGR_DECLARE_TASK(push)
TDGR_DECLARE_TASK(shelf_place)
TDGR_DECLARE_TASK(window_close)
TDGR_DECLARE_TASK(peg_unplug_side)

#undef TDGR_DECLARE_TASK

}  // namespace tdgr
