#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push-back: observation layout, reset ranges and goal") {
  auto task = test::make("push-back-v2");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const Vec3 block = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    test::check_between(block[0], -0.1, 0.1);
    test::check_between(block[1], 0.8, 0.85);
    CHECK(block[2] == doctest::Approx(0.02).epsilon(0.05));
    test::check_between(goal[0], -0.1, 0.1);
    test::check_between(goal[1], 0.6, 0.7);
    CHECK(goal[2] == block[2]);  // the goal takes the block's geom height
    CHECK(xy_dist(block, goal) >= 0.15);
    test::check_upright_xyzw(o);
    test::check_zero_slots(o, 11, 18);                  // no second object
    CHECK(o[3] == doctest::Approx(1.0).epsilon(0.01));  // fingers open
  });
}

TEST_CASE("push-back: object 1 is the geom position with an (x, y, z, w) quaternion") {
  // the block's 1e5 inertia keeps it turned through a step
  test::check_geom_position_and_xyzw_quaternion("push-back", M_PI / 2);
}

TEST_CASE("push-back: success fires at 0.07 from the goal and not before") {
  auto task = test::make("push-back");
  task->reset(3);
  test::check_free_body_success_edge(*task, "objjoint", 1, 0.0705, 0.0695);
  // the test is 3-D: height counts too
  const int q = test::joint_qpos(*task, "objjoint");
  mjData* d = task->data();
  d->qpos[q + 1] = task->goal()[1] + 0.05;
  d->qpos[q + 2] = task->goal()[2] + 0.05;
  test::forward(*task);
  CHECK_FALSE(task->success());
}
