#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("push-wall: observation layout, reset ranges and goal") {
  auto task = test::make("push-wall-v2");
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 puck = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    CHECK(puck[0] >= -0.05);
    CHECK(puck[0] <= 0.05);
    CHECK(puck[1] >= 0.6);
    CHECK(puck[1] <= 0.65);
    CHECK(puck[2] == doctest::Approx(0.02).epsilon(0.05));  // resting height, not the sampled 0.015
    CHECK(goal[0] >= -0.05);
    CHECK(goal[0] <= 0.05);
    CHECK(goal[1] >= 0.85);
    CHECK(goal[1] <= 0.9);
    CHECK(goal[2] == puck[2]);  // the sampled goal z is replaced by the puck's
    CHECK(xy_dist(puck, goal) >= 0.15);
    CHECK(o[7] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[10] == doctest::Approx(1).epsilon(1e-6));
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);
  }
}

TEST_CASE("push-wall: the wall stands between the puck's and the goal's ranges") {
  auto task = test::make("push-wall");
  const int g = mj_name2id(task->model(), mjOBJ_GEOM, "wall_geom");
  REQUIRE(g >= 0);
  task->reset(0);
  const mjtNum* p = task->data()->geom_xpos + 3 * g;
  const mjtNum* s = task->model()->geom_size + 3 * g;
  CHECK(p[0] - s[0] == doctest::Approx(-0.02));
  CHECK(p[0] + s[0] == doctest::Approx(0.22));
  CHECK(p[1] - s[1] == doctest::Approx(0.74));
  CHECK(p[1] + s[1] == doctest::Approx(0.76));
  CHECK(p[2] + s[2] == doctest::Approx(0.12));
}

TEST_CASE("push-wall: object 1 is the geom position with an (x, y, z, w) quaternion") {
  auto task = test::make("push-wall");
  task->reset(5);
  const int q = test::joint_qpos(*task, "objjoint");
  mjData* d = task->data();
  d->qpos[q + 3] = std::cos(M_PI / 6);  // 60 degrees about z
  d->qpos[q + 4] = d->qpos[q + 5] = 0;
  d->qpos[q + 6] = std::sin(M_PI / 6);
  const double a[4] = {0, 0, 0, 0};
  task->step(a);
  const double* o = task->observation();
  CHECK(o[7] == doctest::Approx(0).epsilon(1e-3));
  CHECK(o[8] == doctest::Approx(0).epsilon(1e-3));
  CHECK(o[9] == doctest::Approx(std::sin(M_PI / 6)).epsilon(1e-3));
  CHECK(o[10] == doctest::Approx(std::cos(M_PI / 6)).epsilon(1e-3));
  const int g = mj_name2id(task->model(), mjOBJ_GEOM, "objGeom");
  for (int i = 0; i < 3; ++i) CHECK(o[4 + i] == d->geom_xpos[3 * g + i]);
}

TEST_CASE("push-wall: success fires at 0.07 from the goal and not before") {
  auto task = test::make("push-wall");
  task->reset(3);
  const int q = test::joint_qpos(*task, "objjoint");
  const Vec3 g = task->goal();
  mjData* d = task->data();
  d->qpos[q + 0] = g[0] - 0.0705;
  d->qpos[q + 1] = g[1];
  d->qpos[q + 2] = g[2];
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q + 0] = g[0] - 0.0695;
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("push-wall: the scripted expert succeeds") {
  auto task = test::make("push-wall");
  ExpertController expert(find_task("push-wall")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, 1000 + seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps >= 50);
    CHECK(r.steps <= 130);
  }
}
