#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push-back: observation layout, reset ranges and goal") {
  auto task = test::make("push-back-v2");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 block = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    CHECK(block[0] >= -0.1);
    CHECK(block[0] <= 0.1);
    CHECK(block[1] >= 0.8);
    CHECK(block[1] <= 0.85);
    CHECK(block[2] == doctest::Approx(0.02).epsilon(0.05));
    CHECK(goal[0] >= -0.1);
    CHECK(goal[0] <= 0.1);
    CHECK(goal[1] >= 0.6);
    CHECK(goal[1] <= 0.7);
    CHECK(goal[2] == block[2]);  // the goal takes the block's geom height
    CHECK(xy_dist(block, goal) >= 0.15);
    // upright block: scipy-order quaternion is the identity (0, 0, 0, 1)
    CHECK(o[7] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[10] == doctest::Approx(1).epsilon(1e-6));
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);       // no second object
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
    CHECK(o[3] == doctest::Approx(1.0).epsilon(0.01));      // fingers open
  }
}

TEST_CASE("push-back: object 1 is the geom position with an (x, y, z, w) quaternion") {
  auto task = test::make("push-back");
  task->reset(5);
  const int q = test::joint_qpos(*task, "objjoint");
  mjData* d = task->data();
  // turn the block 90 degrees about z; its 1e5 inertia keeps it there through a step
  d->qpos[q + 3] = std::cos(M_PI / 4);
  d->qpos[q + 4] = d->qpos[q + 5] = 0;
  d->qpos[q + 6] = std::sin(M_PI / 4);
  const double a[4] = {0, 0, 0, 0};
  task->step(a);
  const double* o = task->observation();
  CHECK(o[7] == doctest::Approx(0).epsilon(1e-3));
  CHECK(o[8] == doctest::Approx(0).epsilon(1e-3));
  CHECK(o[9] == doctest::Approx(std::sin(M_PI / 4)).epsilon(1e-3));
  CHECK(o[10] == doctest::Approx(std::cos(M_PI / 4)).epsilon(1e-3));
  const int g = mj_name2id(task->model(), mjOBJ_GEOM, "objGeom");
  for (int i = 0; i < 3; ++i) CHECK(o[4 + i] == d->geom_xpos[3 * g + i]);
}

TEST_CASE("push-back: success fires at 0.07 from the goal and not before") {
  auto task = test::make("push-back");
  task->reset(3);
  const int q = test::joint_qpos(*task, "objjoint");
  const Vec3 g = task->goal();
  mjData* d = task->data();
  d->qpos[q + 0] = g[0];
  d->qpos[q + 1] = g[1] + 0.0705;
  d->qpos[q + 2] = g[2];
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q + 1] = g[1] + 0.0695;
  test::forward(*task);
  CHECK(task->success());
  // the test is 3-D: height counts too
  d->qpos[q + 1] = g[1] + 0.05;
  d->qpos[q + 2] = g[2] + 0.05;
  test::forward(*task);
  CHECK_FALSE(task->success());
}

TEST_CASE("push-back: the scripted expert succeeds") {
  auto task = test::make("push-back");
  ExpertController expert(find_task("push-back")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, 1000 + seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps >= 40);
    CHECK(r.steps <= 130);
  }
}
