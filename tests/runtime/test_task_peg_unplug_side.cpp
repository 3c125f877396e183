#include "runtime/task_test_util.hpp"
#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("peg-unplug-side: reset ranges, observation layout and goal") {
  auto task = test::make("peg-unplug-side-v2");
  const int wall = test::body_id(*task, "box");
  const int plug = test::body_id(*task, "plug1");
  const int end = test::site_id(*task, "pegEnd");
  test::for_each_reset(*task, 200, [&](const double* o) {
    const mjtNum* b = task->model()->body_pos + 3 * wall;
    test::check_between(b[0], -0.25, -0.15);
    test::check_between(b[1], 0.6, 0.8);
    test::check_between(b[2], -0.001, 0.001);
    // the plug sits in the socket at B + (0.044, 0, 0.131), upright and at rest
    const mjtNum* p = task->data()->xpos + 3 * plug;
    test::check_values(p, {b[0] + 0.044, b[1], b[2] + 0.131});
    const int dof = task->model()->jnt_dofadr[task->model()->body_jntadr[plug]];
    for (int i = 0; i < 6; ++i) CHECK(task->data()->qvel[dof + i] == 0.0);
    // obj1 = pegEnd site (plug + 0.04 in x) and the plug's MuJoCo quaternion, w first
    const mjtNum* e = task->data()->site_xpos + 3 * end;
    test::check_values(o + 4, {e[0], e[1], e[2]}, true);
    CHECK(o[4] == doctest::Approx(p[0] + 0.04));
    test::check_values(o + 7, {1, 0, 0, 0});
    test::check_zero_slots(o, 11, 18);  // no second object
    // goal = plug position + (0.15, 0, 0) = initial pegEnd + (0.11, 0, 0)
    test::check_values(o + 36, {p[0] + 0.15, p[1], p[2]});
  });
}

TEST_CASE("peg-unplug-side: success fires within 0.07 of the goal and not before") {
  auto task = test::make("peg-unplug-side");
  task->reset(2);
  const int q = test::joint_qpos(*task, "plug1_joint");
  const double gx = task->goal()[0];
  // pegEnd = plug + 0.04 in x; put pegEnd 0.071 / 0.069 short of the goal along x
  test::check_success_edge(
      *task, [&](double short_of) { task->data()->qpos[q] = gx - 0.04 - short_of; }, 0.071, 0.069);
  // in the socket it is not a success
  task->reset(2);
  CHECK_FALSE(task->success());
}

TEST_CASE("peg-unplug-side: an episode depends on its seed only, not on the previous episode") {
  auto task = test::make("peg-unplug-side");
  ExpertController expert(find_task("peg-unplug-side")->expert);
  EpisodeOptions opt;
  opt.max_steps = 60;
  const EpisodeResult fresh = run_episode(*task, expert, 4, opt);
  const std::array<double, kObsDim> first = [&] {
    std::array<double, kObsDim> o{};
    for (int i = 0; i < kObsDim; ++i) o[i] = task->observation()[i];
    return o;
  }();
  run_episode(*task, expert, 9, opt);  // moves the wall elsewhere
  const EpisodeResult again = run_episode(*task, expert, 4, opt);
  CHECK(again.steps == fresh.steps);
  for (int i = 0; i < kObsDim; ++i) CHECK(task->observation()[i] == first[i]);
}
