#include "runtime/task_test_util.hpp"
#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("peg-unplug-side: reset ranges, observation layout and goal") {
  auto task = test::make("peg-unplug-side-v2");
  const int wall = test::body_id(*task, "box");
  const int plug = test::body_id(*task, "plug1");
  const int end = test::site_id(*task, "pegEnd");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const mjtNum* b = task->model()->body_pos + 3 * wall;
    CHECK(b[0] >= -0.25);
    CHECK(b[0] <= -0.15);
    CHECK(b[1] >= 0.6);
    CHECK(b[1] <= 0.8);
    CHECK(b[2] >= -0.001);
    CHECK(b[2] <= 0.001);
    // the plug sits in the socket at B + (0.044, 0, 0.131), upright and at rest
    const mjtNum* p = task->data()->xpos + 3 * plug;
    CHECK(p[0] == doctest::Approx(b[0] + 0.044));
    CHECK(p[1] == doctest::Approx(b[1]));
    CHECK(p[2] == doctest::Approx(b[2] + 0.131));
    const int dof = task->model()->jnt_dofadr[task->model()->body_jntadr[plug]];
    for (int i = 0; i < 6; ++i) CHECK(task->data()->qvel[dof + i] == 0.0);
    // obj1 = pegEnd site (plug + 0.04 in x) and the plug's MuJoCo quaternion, w first
    const mjtNum* e = task->data()->site_xpos + 3 * end;
    CHECK(o[4] == e[0]);
    CHECK(o[5] == e[1]);
    CHECK(o[6] == e[2]);
    CHECK(o[4] == doctest::Approx(p[0] + 0.04));
    CHECK(o[7] == doctest::Approx(1.0));
    CHECK(o[8] == doctest::Approx(0.0));
    CHECK(o[9] == doctest::Approx(0.0));
    CHECK(o[10] == doctest::Approx(0.0));
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);  // no second object
    // goal = plug position + (0.15, 0, 0) = initial pegEnd + (0.11, 0, 0)
    const Vec3 goal = test::obs3(*task, 36);
    CHECK(goal[0] == doctest::Approx(p[0] + 0.15));
    CHECK(goal[1] == doctest::Approx(p[1]));
    CHECK(goal[2] == doctest::Approx(p[2]));
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

TEST_CASE("peg-unplug-side: success fires within 0.07 of the goal and not before") {
  auto task = test::make("peg-unplug-side");
  task->reset(2);
  const int q = test::joint_qpos(*task, "plug1_joint");
  const Vec3 g = task->goal();
  mjData* d = task->data();
  // pegEnd = plug + 0.04 in x; put pegEnd 0.071 / 0.069 short of the goal along x
  d->qpos[q + 0] = g[0] - 0.04 - 0.071;
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q + 0] = g[0] - 0.04 - 0.069;
  test::forward(*task);
  CHECK(task->success());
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

TEST_CASE("peg-unplug-side: the expert pulls the plug out") {
  auto task = test::make("peg-unplug-side");
  ExpertController expert(find_task("peg-unplug-side")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
  }
}
