#pragma once
// Counts every heap allocation of the process (a replaced global operator new/delete) and every
// allocation MuJoCo makes (mju_user_malloc/mju_user_free). Only the memory test executable links this.
#include <cstddef>

namespace tdgr::test {

struct AllocCounts {
  long cpp_new = 0;
  long cpp_delete = 0;
  long mujoco_malloc = 0;
  long mujoco_free = 0;
  long mujoco_bytes = 0;  // bytes requested from mju_user_malloc
  long total() const { return cpp_new + cpp_delete + mujoco_malloc + mujoco_free; }
};

AllocCounts alloc_counts();
// Routes MuJoCo's allocator through the counter (idempotent).
void install_mujoco_alloc_counter();

}  // namespace tdgr::test
