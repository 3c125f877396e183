#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push-wall: observation layout, reset ranges and goal") {
  auto task = test::make("push-wall-v2");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const Vec3 puck = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    test::check_between(puck[0], -0.05, 0.05);
    test::check_between(puck[1], 0.6, 0.65);
    CHECK(puck[2] == doctest::Approx(0.02).epsilon(0.05));  // resting height, not the sampled 0.015
    test::check_between(goal[0], -0.05, 0.05);
    test::check_between(goal[1], 0.85, 0.9);
    CHECK(goal[2] == puck[2]);  // the sampled goal z is replaced by the puck's
    CHECK(xy_dist(puck, goal) >= 0.15);
    test::check_upright_xyzw(o);
    test::check_zero_slots(o, 11, 18);
  });
}

TEST_CASE("push-wall: the wall stands between the puck's and the goal's ranges") {
  auto task = test::make("push-wall");
  const int g = mj_name2id(task->model(), mjOBJ_GEOM, "wall_geom");
  REQUIRE(g >= 0);
  task->reset(0);
  const mjtNum* p = task->data()->geom_xpos + 3 * g;
  const mjtNum* s = task->model()->geom_size + 3 * g;
  CHECK(p[0] - s[0] == doctest::Approx(-0.02));
  CHECK(p[0] + s[0] == doctest::Approx(0.22));
  CHECK(p[1] - s[1] == doctest::Approx(0.74));
  CHECK(p[1] + s[1] == doctest::Approx(0.76));
  CHECK(p[2] + s[2] == doctest::Approx(0.12));
}

TEST_CASE("push-wall: object 1 is the geom position with an (x, y, z, w) quaternion") {
  test::check_geom_position_and_xyzw_quaternion("push-wall", M_PI / 3);  // 60 degrees about z
}

TEST_CASE("push-wall: success fires at 0.07 from the goal and not before") {
  auto task = test::make("push-wall");
  task->reset(3);
  test::check_free_body_success_edge(*task, "objjoint", 0, -0.0705, -0.0695);
}
