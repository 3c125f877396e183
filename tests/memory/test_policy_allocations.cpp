// The policy loop allocates nothing after start-up: no operator new, no MuJoCo allocation, across 10,000
// control steps and 100 resets for every task, with the paper's learner (49 -> 512 x 4 -> 4; a narrower
// policy under the sanitizers, see step_policy). The arena's
// high-water mark, and the bytes really written (a canary fill), stay within the plan, the plan is
// tight, and it does not grow past a set size. MuJoCo's planned bytes equal what it allocates.
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "memory/alloc_counter.hpp"
#include "runtime/policy_loop_fixture.hpp"

using namespace tdgr;

namespace {

constexpr unsigned char kCanary = 0xA5;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

const test::AlignedBytes& paper_policy() {
  static const test::AlignedBytes file = [] {
    Learner learner(test::learner_config({512, 512, 512, 512}), 42);
    return test::AlignedBytes(test::policy_bytes(learner));
  }();
  return file;
}

// The policy of the per-task runs: the paper's learner, except under the sanitizers, where its 815,620
// multiply-adds a step would make each task's 10,000 steps take over 10 s; there a 49 -> 64 x 2 -> 4
// policy runs the same code (the width changes only the sizes of the products and of the arena).
const test::AlignedBytes& step_policy() {
  if (!kSanitized) return paper_policy();
  static const test::AlignedBytes file = [] {
    Learner learner(test::learner_config({64, 64}), 42);
    return test::AlignedBytes(test::policy_bytes(learner));
  }();
  return file;
}

// 10,000 steps and 100 resets of one task through the policy loop, counting allocations.
void check_task(const char* name) {
  test::install_mujoco_alloc_counter();
  const PolicyModel model = test::loaded_model(step_policy());
  LoopOptions lo;
  lo.max_steps = 100;
  lo.stop_at_success = false;  // every episode runs its 100 steps
  lo.latency_capacity = 10000;
  test::LoopFixture f(model, name, lo, kCanary);
  PolicyLoop& loop = f.loop;
  const RunPlan& plan = f.plan;
  const unsigned char* arena = f.arena.base;

  const test::AllocCounts before = test::alloc_counts();
  long steps = 0;
  for (int episode = 0; episode < 100; ++episode)
    steps += loop.run_episode(policy_episode_seed(1, name, episode)).steps;
  const LatencySummary lat = loop.policy_latency();  // summarising allocates nothing either
  const test::AllocCounts after = test::alloc_counts();

  CHECK(steps == 10000);
  CHECK(lat.total == 10000);
  CHECK(after.cpp_new == before.cpp_new);
  CHECK(after.cpp_delete == before.cpp_delete);
  CHECK(after.mujoco_malloc == before.mujoco_malloc);
  CHECK(after.mujoco_free == before.mujoco_free);
  CHECK(loop.faults().faulted_episodes == 0);

  // The arena: high-water within the plan, and the bytes really written end within 5% of it.
  CHECK(loop.arena().high_water() <= plan.arena_bytes);
  std::size_t touched = plan.arena_bytes;
  while (touched > 0 && arena[touched - 1] == kCanary) --touched;
  CHECK(touched <= plan.arena_bytes);
  CHECK(static_cast<double>(plan.arena_bytes) <= 1.05 * static_cast<double>(touched));
  CHECK(f.task->data()->maxuse_stack < f.task->data()->nstack);
  MESSAGE(std::string(name) << ": plan " << plan.arena_bytes << " B, high-water " << loop.arena().high_water()
                            << " B, written up to " << touched << " B; p50 " << lat.p50_us << " us, p99 "
                            << lat.p99_us << " us");
}

}  // namespace

TEST_CASE("policy allocations: the counters see allocations (positive control)") {
  test::install_mujoco_alloc_counter();
  const test::AllocCounts before = test::alloc_counts();
  auto* v = new std::vector<float>(100);
  delete v;
  Status s;
  auto task = create_task("push", &s);  // MuJoCo allocates the model and data
  REQUIRE(task);
  mjData* d = mj_makeData(task->model());
  mj_deleteData(d);
  const test::AllocCounts after = test::alloc_counts();
  CHECK(after.cpp_new - before.cpp_new >= 2);
  CHECK(after.cpp_delete - before.cpp_delete >= 2);
  CHECK(after.mujoco_malloc - before.mujoco_malloc >= 3);
  CHECK(after.mujoco_free - before.mujoco_free >= 3);
}

TEST_CASE("policy allocations: MuJoCo allocates exactly the planned data bytes") {
  test::install_mujoco_alloc_counter();
  for (int t = 0; t < task_count(); ++t) {
    auto task = test::make(task_entry(t).info.name);
    const MujocoMemory mem = mujoco_memory(task->model());
    const test::AllocCounts a = test::alloc_counts();
    mjData* d = mj_makeData(task->model());
    const test::AllocCounts b = test::alloc_counts();
    mjModel* m = mj_copyModel(nullptr, task->model());
    const test::AllocCounts c = test::alloc_counts();
    mj_deleteModel(m);
    mj_deleteData(d);
    CAPTURE(task_entry(t).info.name);
    CHECK(b.mujoco_bytes - a.mujoco_bytes == static_cast<long>(mem.data_bytes));
    CHECK(c.mujoco_bytes - b.mujoco_bytes == static_cast<long>(mem.model_bytes));
  }
}

TEST_CASE("policy allocations: the plan of the paper's learner does not grow") {
  const PolicyModel model = test::loaded_model(paper_policy());
  LoopOptions lo;
  lo.latency_capacity = 20000;
  RunPlan plan;
  REQUIRE(plan_policy_run(model, nullptr, lo, &plan).ok());
  // Two rings of 20,000 uint32 (160,000 B) + input 49, hidden 2 x 512 and output 4 floats, each part
  // 64-byte aligned: 164,368 B. A change that grows it by more than 2% must update this figure on purpose.
  constexpr std::size_t kExpected = 164368;
  MESSAGE("arena plan " << plan.arena_bytes << " B in " << plan.num_parts << " parts");
  CHECK(plan.arena_bytes <= kExpected * 102 / 100);
  CHECK(plan.arena_bytes >= kExpected * 98 / 100);
  std::size_t activations = 0;
  for (int i = 0; i < plan.num_parts; ++i)
    if (std::strncmp(plan.parts[i].tag, "activations", 11) == 0) activations += plan.parts[i].bytes;
  CHECK(activations == (49 + 1024 + 4) * sizeof(float));
}

#define TDGR_POLICY_TASK_CASE(name) \
  TEST_CASE("policy allocations: none in 10,000 steps and 100 resets: " name) { check_task(name); }
TDGR_POLICY_TASK_CASE("hammer")
TDGR_POLICY_TASK_CASE("push-wall")
TDGR_POLICY_TASK_CASE("faucet-close")
TDGR_POLICY_TASK_CASE("push-back")
TDGR_POLICY_TASK_CASE("stick-pull")
TDGR_POLICY_TASK_CASE("handle-press-side")
TDGR_POLICY_TASK_CASE("push")
TDGR_POLICY_TASK_CASE("shelf-place")
TDGR_POLICY_TASK_CASE("window-close")
TDGR_POLICY_TASK_CASE("peg-unplug-side")

TEST_CASE("policy allocations: the realtime loop (paced, spinning, warming the weights) allocates nothing") {
  test::install_mujoco_alloc_counter();
  const PolicyModel model = test::loaded_model(step_policy());
  LoopOptions lo;
  lo.max_steps = 20;
  lo.stop_at_success = false;
  lo.latency_capacity = 100;
  lo.realtime = true;
  lo.spin_s = 2e-3;
  lo.warm_weights = true;
  test::LoopFixture f(model, "push", lo);
  const test::AllocCounts before = test::alloc_counts();
  CHECK(f.loop.run_episode(3).steps == 20);
  const test::AllocCounts after = test::alloc_counts();
  CHECK(after.cpp_new == before.cpp_new);
  CHECK(after.mujoco_malloc == before.mujoco_malloc);
}
