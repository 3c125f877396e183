#include "runtime/task_test_util.hpp"
#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("handle-press-side: reset ranges, observation layout and goal") {
  auto task = test::make("handle-press-side-v2");
  const int box = test::body_id(*task, "box");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const mjtNum* b = task->model()->body_pos + 3 * box;
    CHECK(b[0] >= -0.35);
    CHECK(b[0] <= -0.25);
    CHECK(b[1] >= 0.65);
    CHECK(b[1] <= 0.75);
    CHECK(b[2] >= -0.001);
    CHECK(b[2] <= 0.001);
    // handleStart on top of the grip with the lever at -0.001; goal = goalPress site
    const Vec3 handle = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    CHECK(handle[0] == doctest::Approx(b[0] + 0.216));
    CHECK(handle[1] == doctest::Approx(b[1]));
    CHECK(handle[2] == doctest::Approx(b[2] + 0.171));
    CHECK(goal[0] == doctest::Approx(b[0] + 0.216));
    CHECK(goal[1] == doctest::Approx(b[1]));
    CHECK(goal[2] == doctest::Approx(b[2] + 0.075));
    const Vec3 site = {task->data()->site_xpos[3 * test::site_id(*task, "goalPress")],
                       task->data()->site_xpos[3 * test::site_id(*task, "goalPress") + 1],
                       task->data()->site_xpos[3 * test::site_id(*task, "goalPress") + 2]};
    CHECK(dist3(site, goal) < 1e-12);
    for (int i = 7; i < 18; ++i) CHECK(o[i] == 0.0);        // zero quaternion, no second object
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

TEST_CASE("handle-press-side: success fires within 0.02 of the press goal and not before") {
  auto task = test::make("handle-press-side");
  task->reset(5);
  const int q = test::joint_qpos(*task, "handle");

  mjData* d = task->data();
  // handleStart z = B.z + 0.172 + q; goal z = B.z + 0.075: success needs q <= -0.077
  d->qpos[q] = -0.0765;
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q] = -0.0775;
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("handle-press-side: the expert presses the lever down") {
  auto task = test::make("handle-press-side");
  ExpertController expert(find_task("handle-press-side")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps < 100);
  }
}
