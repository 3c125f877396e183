#include <cmath>

#include "runtime/task_test_util.hpp"
#include "tdgr/task_registry.hpp"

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
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const mjtNum* b = task->model()->body_pos + 3 * base;
    CHECK(b[0] >= -0.1);
    CHECK(b[0] <= 0.1);
    CHECK(b[1] >= 0.8);
    CHECK(b[1] <= 0.85);
    CHECK(b[2] == 0.0);
    CHECK(task->data()->qpos[test::joint_qpos(*task, "knob_Joint_1")] == 0.0);
    // obj1 = tip site - 0.01 in z, with fresh kinematics (no stale first observation)
    const mjtNum* s = task->data()->site_xpos + 3 * tip;
    CHECK(o[4] == doctest::Approx(s[0]));
    CHECK(o[5] == doctest::Approx(s[1]));
    CHECK(o[6] == doctest::Approx(s[2] - 0.01));
    CHECK(o[4] == doctest::Approx(b[0] + 0.015));
    CHECK(o[5] == doctest::Approx(b[1] - 0.175));
    CHECK(o[6] == doctest::Approx(0.114));
    // the static base's MuJoCo quaternion, w first
    CHECK(o[7] == 1.0);
    CHECK(o[8] == 0.0);
    CHECK(o[9] == 0.0);
    CHECK(o[10] == 0.0);
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);
    const Vec3 goal = test::obs3(*task, 36);
    CHECK(goal[0] == doctest::Approx(b[0] - 0.175));
    CHECK(goal[1] == doctest::Approx(b[1]));
    CHECK(goal[2] == doctest::Approx(0.125));
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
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
  const int q = test::joint_qpos(*task, "knob_Joint_1");
  mjData* d = task->data();
  d->qpos[q] = q_star + 0.003;
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q] = q_star - 0.003;
  test::forward(*task);
  CHECK(task->success());
  d->qpos[q] = -1.57;  // fully closed
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("faucet-close: the expert turns the handle closed") {
  auto task = test::make("faucet-close");
  ExpertController expert(find_task("faucet-close")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps < 120);
  }
}
