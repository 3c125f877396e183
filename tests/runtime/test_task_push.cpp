#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push: observation layout, reset ranges and goal") {
  auto task = test::make("push-v2");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 puck = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    CHECK(puck[0] >= -0.1);
    CHECK(puck[0] <= 0.1);
    CHECK(puck[1] >= 0.6);
    CHECK(puck[1] <= 0.7);
    CHECK(goal[0] >= -0.1);
    CHECK(goal[0] <= 0.1);
    CHECK(goal[1] >= 0.8);
    CHECK(goal[1] <= 0.9);
    CHECK(goal[2] == doctest::Approx(0.02));
    CHECK(xy_dist(puck, goal) >= 0.15);
    // upright puck: scipy-order quaternion is the identity (0, 0, 0, 1)
    CHECK(o[7] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[10] == doctest::Approx(1).epsilon(1e-6));
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);       // no second object
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

TEST_CASE("push: success fires at 0.05 from the goal and not before") {
  auto task = test::make("push");
  task->reset(3);
  const int q = test::joint_qpos(*task, "objjoint");
  const Vec3 g = task->goal();
  mjData* d = task->data();
  d->qpos[q + 0] = g[0] + 0.051;
  d->qpos[q + 1] = g[1];
  d->qpos[q + 2] = g[2];
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q + 0] = g[0] + 0.049;
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("push: the scripted expert succeeds") {
  auto task = test::make("push");
  ExpertController expert(find_task("push")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps > 30);
    CHECK(r.steps < 100);
  }
}
