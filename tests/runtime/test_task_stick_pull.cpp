#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("stick-pull: observation layout, reset ranges and goal") {
  auto task = test::make("stick-pull-v2");
  test::for_each_reset(*task, 100, [&](const double* o) {
    const Vec3 stick = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    test::check_between(stick[0], -0.1, 0.0);
    test::check_between(stick[1], 0.55, 0.65);
    CHECK(stick[2] == doctest::Approx(0.02));
    test::check_between(goal[0], 0.35, 0.45);
    test::check_between(goal[1], 0.45, 0.55);
    CHECK(goal[2] == doctest::Approx(0.02));
    CHECK(xy_dist(stick, goal) >= 0.1);
    for (int i = 0; i < 3; ++i) CHECK(o[36 + i] == task->goal()[i]);
    // the thermos starts with its slides at (0, 0.09): the insertion site at (0.2, 0.6, 0.132)
    test::check_values(o + 11, {0.2, 0.6, 0.132});
    test::check_upright_xyzw(o);        // the stick lies along x
    test::check_zero_slots(o, 14, 18);  // the insertion site has no quaternion
  });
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
