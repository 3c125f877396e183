// Reset and step of every task allocate nothing once the task is constructed: no operator new, no
// MuJoCo allocation, across 10,000 expert-driven steps and 100 resets per task.
#include <doctest/doctest.h>

#include <memory>
#include <vector>

#include "memory/alloc_counter.hpp"
#include "runtime/task_test_util.hpp"
#include "tdgr/control_loop.hpp"
#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("allocation counters see allocations (positive control)") {
  test::install_mujoco_alloc_counter();
  const test::AllocCounts before = test::alloc_counts();
  auto* v = new std::vector<int>(1000);
  delete v;
  Status s;
  auto task = create_task("push", &s);  // loads a scene: MuJoCo allocates its model and data
  REQUIRE_MESSAGE(task, s.what());
  const test::AllocCounts after = test::alloc_counts();
  CHECK(after.cpp_new - before.cpp_new >= 2);
  CHECK(after.cpp_delete - before.cpp_delete >= 2);
  CHECK(after.mujoco_malloc - before.mujoco_malloc >= 2);
}

TEST_CASE("reset and step allocate nothing, for every task") {
  test::install_mujoco_alloc_counter();
  for (int i = 0; i < task_count(); ++i) {
    const TaskEntry& e = task_entry(i);
    const std::string name = e.info.name;
    CAPTURE(name);
    auto task = test::make(e.info.name);
    ExpertController expert(e.expert);
    task->reset(0);  // anything lazy happens here, before counting

    const test::AllocCounts before = test::alloc_counts();
    int steps = 0, resets = 0;
    std::uint32_t faults = 0;
    double action[kActionDim];
    for (int episode = 0; episode < 100; ++episode) {
      task->reset(1000 + episode);
      ++resets;
      for (int t = 0; t < 100; ++t, ++steps) {
        expert.act(*task, action);
        faults |= task->step(action).faults;
      }
    }
    const test::AllocCounts after = test::alloc_counts();
    CHECK(resets == 100);
    CHECK(steps == 10000);
    CHECK(after.cpp_new == before.cpp_new);
    CHECK(after.cpp_delete == before.cpp_delete);
    CHECK(after.mujoco_malloc == before.mujoco_malloc);
    CHECK(after.mujoco_free == before.mujoco_free);
    CHECK(faults == 0);
    // The scene's sized MuJoCo stack must hold what the steps used.
    CHECK(task->data()->maxuse_stack < task->data()->nstack);
    MESSAGE(name << ": maxuse_stack " << task->data()->maxuse_stack << " of " << task->data()->nstack
                 << ", maxuse_con " << task->data()->maxuse_con << ", maxuse_efc "
                 << task->data()->maxuse_efc);
  }
}
