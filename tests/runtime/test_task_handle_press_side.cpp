#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("handle-press-side: reset ranges, observation layout and goal") {
  auto task = test::make("handle-press-side-v2");
  const int box = test::body_id(*task, "box");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const mjtNum* b = task->model()->body_pos + 3 * box;
    test::check_between(b[0], -0.35, -0.25);
    test::check_between(b[1], 0.65, 0.75);
    test::check_between(b[2], -0.001, 0.001);
    // handleStart on top of the grip with the lever at -0.001; goal = goalPress site
    test::check_values(o + 4, {b[0] + 0.216, b[1], b[2] + 0.171});
    test::check_values(o + 36, {b[0] + 0.216, b[1], b[2] + 0.075});
    const mjtNum* site = task->data()->site_xpos + 3 * test::site_id(*task, "goalPress");
    CHECK(dist3({site[0], site[1], site[2]}, test::obs3(*task, 36)) < 1e-12);
    test::check_zero_slots(o, 7, 18);  // zero quaternion, no second object
  });
}

TEST_CASE("handle-press-side: success fires within 0.02 of the press goal and not before") {
  auto task = test::make("handle-press-side");
  task->reset(5);
  // handleStart z = B.z + 0.172 + q; goal z = B.z + 0.075: success needs q <= -0.077
  test::check_joint_success_edge(*task, "handle", -0.0765, -0.0775);
}
