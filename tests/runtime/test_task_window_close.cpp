#include "runtime/task_test_util.hpp"
#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("window-close: reset ranges, observation layout and goal") {
  auto task = test::make("window-close-v2");
  const int frame = test::body_id(*task, "window");
  const int site = test::site_id(*task, "handleCloseStart");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const mjtNum* w = task->model()->body_pos + 3 * frame;
    CHECK(w[0] == 0.0);
    CHECK(w[1] >= 0.75);
    CHECK(w[1] <= 0.9);
    CHECK(w[2] == 0.2);
    CHECK(task->data()->qpos[test::joint_qpos(*task, "window_slide")] == 0.2);
    // the handle site of the open pane, W + (0.21, -0.095, 0), with fresh kinematics (no stale frame)
    const mjtNum* s = task->data()->site_xpos + 3 * site;
    CHECK(o[4] == s[0]);
    CHECK(o[5] == s[1]);
    CHECK(o[6] == s[2]);
    CHECK(o[4] == doctest::Approx(w[0] + 0.21));
    CHECK(o[5] == doctest::Approx(w[1] - 0.095));
    CHECK(o[6] == doctest::Approx(w[2]));
    for (int i = 7; i < 18; ++i) CHECK(o[i] == 0.0);  // zero quaternion, no second object
    const Vec3 goal = test::obs3(*task, 36);
    CHECK(goal[0] == w[0]);
    CHECK(goal[1] == w[1]);
    CHECK(goal[2] == w[2]);
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

TEST_CASE("window-close: success fires within 0.05 of the goal in x and not before") {
  auto task = test::make("window-close");
  task->reset(11);
  const int q = test::joint_qpos(*task, "window_slide");
  mjData* d = task->data();
  // handle x = W.x + q + 0.01: success needs q <= 0.04
  d->qpos[q] = 0.041;
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q] = 0.039;
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("window-close: the expert slides the window shut") {
  auto task = test::make("window-close");
  ExpertController expert(find_task("window-close")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps < 120);
  }
}
