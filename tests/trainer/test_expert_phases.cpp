// The phase statistics of tdgr data-info --compare on demonstrations whose grasp and grip are known, and
// on real expert demonstrations.
#include <doctest/doctest.h>

#include "tdgr/task.hpp"
#include "trainer/collect.hpp"
#include "trainer/expert_phases.hpp"

using namespace tdgr;

namespace {
// A demonstration of `length` steps that closes the gripper from step `grasp` on (-1: never), with the
// grip reading 0.9 while open and `held` after closing.
Trajectory demo(int task_index, int length, int grasp, float held) {
  Trajectory t;
  t.task_index = task_index;
  t.length = length;
  t.observations.assign(static_cast<size_t>(length) * kObsDim, 0.0f);
  t.actions.assign(static_cast<size_t>(length) * kActionDim, 0.0f);
  for (int s = 0; s < length; ++s) {
    const bool closed = grasp >= 0 && s >= grasp;
    t.actions[static_cast<size_t>(s) * kActionDim + 3] = closed ? 1.0f : -1.0f;
    t.observations[static_cast<size_t>(s) * kObsDim + 3] =
        closed && s >= grasp + kGripSettleSteps ? held : 0.9f;
  }
  return t;
}
}  // namespace

TEST_CASE("expert phases: the grasp, the phase after it and the held grip, per task") {
  Dataset ds;
  ds.tasks = {"push", "faucet-close"};
  ds.trajectories = {demo(0, 60, 20, 0.5f), demo(0, 80, 30, 0.6f), demo(1, 50, -1, 0.f),
                     demo(1, 40, 0, 0.3f)};
  const std::vector<TaskPhases> p = task_phases(ds);
  REQUIRE(p.size() == 2);
  CHECK(p[0].task == "push");
  CHECK(p[0].demonstrations == 2);
  CHECK(p[0].mean_length == doctest::Approx(70));
  CHECK(p[0].grasped == 2);
  CHECK(p[0].mean_phase_steps == doctest::Approx((40 + 50) / 2.0));
  CHECK(p[0].mean_held_grip == doctest::Approx(0.55));
  CHECK(p[1].demonstrations == 2);
  CHECK(p[1].grasped == 0);  // never closed, or closed from the first step: no phase, no grip
  CHECK(p[1].mean_phase_steps < 0);
  CHECK(p[1].mean_held_grip < 0);
}

TEST_CASE("expert phases: real push demonstrations grasp, and hold the puck with the fingers part closed") {
  CollectOptions co;
  co.tasks = {"push"};
  co.per_task = 4;
  const Dataset ds = collect_demonstrations(co, nullptr);
  const std::vector<TaskPhases> p = task_phases(ds);
  REQUIRE(p.size() == 1);
  CHECK(p[0].grasped == 4);
  CHECK(p[0].mean_phase_steps > 10);
  CHECK(p[0].mean_phase_steps < p[0].mean_length);
  CHECK(p[0].mean_held_grip > 0.2);  // the puck keeps the fingers apart (closed empty they read near 0)
  CHECK(p[0].mean_held_grip < 0.9);
}
