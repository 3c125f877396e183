#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("window-close: reset ranges, observation layout and goal") {
  auto task = test::make("window-close-v2");
  const int frame = test::body_id(*task, "window");
  const int site = test::site_id(*task, "handleCloseStart");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const mjtNum* w = task->model()->body_pos + 3 * frame;
    CHECK(w[0] == 0.0);
    test::check_between(w[1], 0.75, 0.9);
    CHECK(w[2] == 0.2);
    CHECK(task->data()->qpos[test::joint_qpos(*task, "window_slide")] == 0.2);
    // the handle site of the open pane, W + (0.21, -0.095, 0), with fresh kinematics (no stale frame)
    const mjtNum* s = task->data()->site_xpos + 3 * site;
    test::check_values(o + 4, {s[0], s[1], s[2]}, true);
    test::check_values(o + 4, {w[0] + 0.21, w[1] - 0.095, w[2]});
    test::check_zero_slots(o, 7, 18);                      // zero quaternion, no second object
    test::check_values(o + 36, {w[0], w[1], w[2]}, true);  // the goal is the frame's position
  });
}

TEST_CASE("window-close: success fires within 0.05 of the goal in x and not before") {
  auto task = test::make("window-close");
  task->reset(11);
  // handle x = W.x + q + 0.01: success needs q <= 0.04
  test::check_joint_success_edge(*task, "window_slide", 0.041, 0.039);
}
