#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("shelf-place: observation layout, reset ranges, shelf and goal") {
  auto task = test::make("shelf-place-v2");
  const int shelf = test::body_id(*task, "shelf");
  const int goal_site = test::site_id(*task, "goal");
  test::for_each_reset(*task, 100, [&](const double* o) {
    const Vec3 block = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    test::check_between(block[0], -0.1, 0.1);
    test::check_between(block[1], 0.5, 0.6);
    CHECK(block[2] == doctest::Approx(0.02));
    test::check_between(goal[0], -0.1, 0.1);
    test::check_between(goal[1], 0.8, 0.9);
    test::check_between(goal[2], 0.299, 0.301);
    CHECK(xy_dist(block, goal) >= 0.1);
    for (int i = 0; i < 3; ++i) {
      CHECK(o[36 + i] == task->goal()[i]);
      // the static shelf stands on the table under the goal; its goal site marks the goal
      CHECK(task->data()->xpos[3 * shelf + i] == doctest::Approx(goal[i] - (i == 2 ? 0.3 : 0.0)));
      CHECK(task->data()->site_xpos[3 * goal_site + i] == doctest::Approx(goal[i]));
    }
    test::check_upright_xyzw(o);        // the block cannot rotate
    test::check_zero_slots(o, 11, 18);  // no second object
  });
}

TEST_CASE("shelf-place: success fires at 0.07 from the goal and not before") {
  auto task = test::make("shelf-place");
  task->reset(5);
  test::check_free_body_success_edge(*task, "objjoint", 1, -0.071, -0.069);
  // a block resting on the upper board (centre 0.03 below the goal) counts
  const int q = test::joint_qpos(*task, "objjoint");
  task->data()->qpos[q + 1] = task->goal()[1];
  task->data()->qpos[q + 2] = task->goal()[2] - 0.03;
  test::forward(*task);
  CHECK(task->success());
}
