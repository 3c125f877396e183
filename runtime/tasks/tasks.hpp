#pragma once
// What a task's file (one under runtime/tasks/) defines: its Task subclass, its scripted expert and its
// registry row (TDGR_DEFINE_TASK, whose factory is make_task<ThatSubclass>), and the hand settings the
// rows share. runtime/task_registry.cpp lists the rows by id, in CW10 order; adding a task is its file,
// its scene under models/, that one id and its expert's row in tests/runtime/test_task_experts.cpp.
#include <memory>

#include "tdgr/expert.hpp"
#include "tdgr/task.hpp"
#include "tdgr/task_registry.hpp"

namespace tdgr {

// cw10-tasks.md §3: the mocap clip box of most tasks (two widen it) and the two hand starts.
constexpr Vec3 kHandLow{-0.5, 0.40, 0.05};
constexpr Vec3 kHandHigh{0.5, 1.0, 0.5};
constexpr Vec3 kHandNear{0, 0.4, 0.2};  // hand_init of hammer, faucet-close, window-close
constexpr Vec3 kHandMid{0, 0.6, 0.2};   // hand_init of the others

}  // namespace tdgr

// Defines the registry row of task `id` (listed by the same id in runtime/task_registry.cpp).
#define TDGR_DEFINE_TASK(id)                \
  extern const ::tdgr::TaskEntry id##_task; \
  const ::tdgr::TaskEntry id##_task
