#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

namespace {
// Distance from the observed handle tip to the goal at hinge angle q (tip at (0.015, -0.175) from the
// hinge, observed 0.01 below the hinge height 0.124; goal at base + (-0.175, 0, 0.125)).
double tip_goal_distance(double q) {
  const double x = 0.015 * std::cos(q) + 0.175 * std::sin(q), y = 0.015 * std::sin(q) - 0.175 * std::cos(q);
  return std::sqrt((x + 0.175) * (x + 0.175) + y * y + 0.011 * 0.011);
}
}  // namespace

TEST_CASE("faucet-close: reset ranges, observation layout and goal") {
  auto task = test::make("faucet-close-v2");
  const int base = test::body_id(*task, "faucetBase");
  const int tip = test::site_id(*task, "handleStartClose");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const mjtNum* b = task->model()->body_pos + 3 * base;
    test::check_between(b[0], -0.1, 0.1);
    test::check_between(b[1], 0.8, 0.85);
    CHECK(b[2] == 0.0);
    CHECK(task->data()->qpos[test::joint_qpos(*task, "knob_Joint_1")] == 0.0);
    // obj1 = tip site - 0.01 in z, with fresh kinematics (no stale first observation)
    const mjtNum* s = task->data()->site_xpos + 3 * tip;
    test::check_values(o + 4, {s[0], s[1], s[2] - 0.01});
    test::check_values(o + 4, {b[0] + 0.015, b[1] - 0.175, 0.114});
    test::check_values(o + 7, {1, 0, 0, 0}, true);  // the static base's MuJoCo quaternion, w first
    test::check_zero_slots(o, 11, 18);
    test::check_values(o + 36, {b[0] - 0.175, b[1], 0.125});  // the goal
  });
}

TEST_CASE("faucet-close: success fires within 0.07 of the goal and not before") {
  auto task = test::make("faucet-close");
  task->reset(7);
  // the hinge angle where the tip is exactly 0.07 from the goal (distance falls as q goes negative)
  double lo = -1.57, hi = 0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tip_goal_distance(mid) <= 0.07 ? lo : hi) = mid;
  }
  const double q_star = 0.5 * (lo + hi);
  CHECK(q_star == doctest::Approx(-1.2).epsilon(0.05));  // ~70 deg clockwise, as the spec says
  test::check_joint_success_edge(*task, "knob_Joint_1", q_star + 0.003, q_star - 0.003);
  task->data()->qpos[test::joint_qpos(*task, "knob_Joint_1")] = -1.57;  // fully closed
  test::forward(*task);
  CHECK(task->success());
}
