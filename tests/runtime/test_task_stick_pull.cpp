#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("stick-pull: observation layout, reset ranges and goal") {
  auto task = test::make("stick-pull-v2");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 stick = test::obs3(*task, 4), ins = test::obs3(*task, 11), goal = test::obs3(*task, 36);
    CHECK(stick[0] >= -0.1);
    CHECK(stick[0] <= 0.0);
    CHECK(stick[1] >= 0.55);
    CHECK(stick[1] <= 0.65);
    CHECK(stick[2] == doctest::Approx(0.02));
    CHECK(goal[0] >= 0.35);
    CHECK(goal[0] <= 0.45);
    CHECK(goal[1] >= 0.45);
    CHECK(goal[1] <= 0.55);
    CHECK(goal[2] == doctest::Approx(0.02));
    CHECK(xy_dist(stick, goal) >= 0.1);
    for (int i = 0; i < 3; ++i) CHECK(o[36 + i] == task->goal()[i]);
    // the thermos starts with its slides at (0, 0.09): the insertion site at (0.2, 0.6, 0.132)
    CHECK(ins[0] == doctest::Approx(0.2));
    CHECK(ins[1] == doctest::Approx(0.6));
    CHECK(ins[2] == doctest::Approx(0.132));
    // stick lying along x: scipy-order identity quaternion (0, 0, 0, 1)
    CHECK(o[7] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[8] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[9] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[10] == doctest::Approx(1).epsilon(1e-6));
    for (int i = 14; i < 18; ++i) CHECK(o[i] == 0.0);       // the insertion site has no quaternion
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

namespace {
// Put the insertion site at goal + (dx, dy, 0.112) by moving the thermos slides, and the stick so that
// its end sits at insertion + end_offset (stick along x, identity orientation).
void pose(Task& t, double dx, double dy, const Vec3& end_offset) {
  mjData* d = t.data();
  const Vec3 g = t.goal();
  const double ix = g[0] + dx, iy = g[1] + dy;
  d->qpos[test::joint_qpos(t, "thermos_slidex")] = ix - 0.2;         // body x = 0.2 + q
  d->qpos[test::joint_qpos(t, "thermos_slidey")] = iy + 0.09 - 0.6;  // insertion y = body y - 0.09
  const int q = test::joint_qpos(t, "stickjoint");
  d->qpos[q + 0] = ix + end_offset[0] - 0.05;  // stick_end is 0.05 ahead of the stick's centre
  d->qpos[q + 1] = iy + end_offset[1];
  d->qpos[q + 2] = 0.132 + end_offset[2];
  d->qpos[q + 3] = 1, d->qpos[q + 4] = d->qpos[q + 5] = d->qpos[q + 6] = 0;
  test::forward(t);
}
}  // namespace

TEST_CASE("stick-pull: success needs the thermos within 0.12 of the goal and the stick through the loop") {
  auto task = test::make("stick-pull");
  task->reset(7);
  const Vec3 through{0.02, 0, 0};
  // insertion is 0.112 above the goal: 3-D distance 0.12 means 0.0431 in the plane
  const double dz = 0.132 - 0.02;
  pose(*task, std::sqrt(0.121 * 0.121 - dz * dz), 0, through);
  CHECK_FALSE(task->success());
  pose(*task, std::sqrt(0.119 * 0.119 - dz * dz), 0, through);
  CHECK(task->success());
  pose(*task, 0, -std::sqrt(0.121 * 0.121 - dz * dz), through);
  CHECK_FALSE(task->success());
  pose(*task, 0, 0, through);
  CHECK(task->success());
  // the stick end must be at or past the insertion site in x
  pose(*task, 0, 0, {-0.001, 0, 0});
  CHECK_FALSE(task->success());
  pose(*task, 0, 0, {0.001, 0, 0});
  CHECK(task->success());
  // and within 0.04 in y and 0.06 in z of it
  pose(*task, 0, 0, {0.02, 0.041, 0});
  CHECK_FALSE(task->success());
  pose(*task, 0, 0, {0.02, -0.039, 0});
  CHECK(task->success());
  pose(*task, 0, 0, {0.02, 0, -0.061});
  CHECK_FALSE(task->success());
  pose(*task, 0, 0, {0.02, 0, 0.059});
  CHECK(task->success());
}

TEST_CASE("stick-pull: the expert hooks the thermos and drags it to the goal") {
  auto task = test::make("stick-pull");
  ExpertController expert(task_entry(task->info().index).expert);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps >= 60);
    CHECK(r.steps <= 160);
    // the thermos was dragged: the insertion site moved at least 0.1 in +x from 0.2
    CHECK(task->observation()[11] > 0.3);
  }
}
