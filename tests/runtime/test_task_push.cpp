#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push: observation layout, reset ranges and goal") {
  auto task = test::make("push-v2");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const Vec3 puck = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    test::check_between(puck[0], -0.1, 0.1);
    test::check_between(puck[1], 0.6, 0.7);
    test::check_between(goal[0], -0.1, 0.1);
    test::check_between(goal[1], 0.8, 0.9);
    CHECK(goal[2] == doctest::Approx(0.02));
    CHECK(xy_dist(puck, goal) >= 0.15);
    test::check_upright_xyzw(o);
    test::check_zero_slots(o, 11, 18);  // no second object
  });
}

TEST_CASE("push: success fires at 0.05 from the goal and not before") {
  auto task = test::make("push");
  task->reset(3);
  test::check_free_body_success_edge(*task, "objjoint", 0, 0.051, 0.049);
}
