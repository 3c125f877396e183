#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("hammer: observation layout, reset ranges and goal") {
  auto task = test::make("hammer-v2");
  const int hammer = test::body_id(*task, "hammer");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {  // a hammer reset costs ~6 ms
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 h = test::obs3(*task, 4);
    CHECK(h[0] >= -0.1);
    CHECK(h[0] <= 0.1);
    CHECK(h[1] >= 0.4);
    CHECK(h[1] <= 0.5);
    CHECK(h[2] == 0.0);  // written at table height; it pops up on the first steps
    // MuJoCo body quaternion, w first: the settled hammer is nearly level (tilted a little about y)
    for (int i = 0; i < 4; ++i) CHECK(o[7 + i] == task->data()->xquat[4 * hammer + i]);
    CHECK(o[7] > 0.99);
    CHECK(std::fabs(o[8]) < 0.01);
    CHECK(std::fabs(o[10]) < 0.01);
    // the nail at q = 0 and its identity quaternion
    CHECK(o[11] == doctest::Approx(0.24));
    CHECK(o[12] == doctest::Approx(0.64));
    CHECK(o[13] == doctest::Approx(0.11));
    CHECK(o[14] == 1.0);
    CHECK(o[15] == 0.0);
    CHECK(o[16] == 0.0);
    CHECK(o[17] == 0.0);
    // constant goal
    CHECK(o[36] == 0.24);
    CHECK(o[37] == 0.74);
    CHECK(o[38] == 0.11);
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);
  }
}

TEST_CASE("hammer: the hammer's mass and the nail's travel follow the spec") {
  auto task = test::make("hammer");
  const mjModel* m = task->model();
  const int hammer = test::body_id(*task, "hammer");
  CHECK(m->body_mass[hammer] == doctest::Approx(1.1));
  CHECK(m->body_ipos[3 * hammer] == doctest::Approx(0.1455).epsilon(0.01));
  const int nail = test::body_id(*task, "nail_link");
  CHECK(m->body_mass[nail] == doctest::Approx(0.089));
  const int j = mj_name2id(m, mjOBJ_JOINT, "NailSlideJoint");
  REQUIRE(j >= 0);
  CHECK(m->jnt_range[2 * j] == 0.0);
  CHECK(m->jnt_range[2 * j + 1] == doctest::Approx(0.1));
}

TEST_CASE("hammer: the nail moves obj2 and success fires just past 0.09") {
  auto task = test::make("hammer");
  task->reset(3);
  const int q = test::joint_qpos(*task, "NailSlideJoint");
  mjData* d = task->data();
  d->qpos[q] = 0.0899;
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q] = 0.0901;
  test::forward(*task);
  CHECK(task->success());
  // obj2 follows the nail body
  d->qpos[q] = 0.05;
  const double a[4] = {0, 0, 0, 0};
  task->step(a);
  CHECK(task->observation()[12] == doctest::Approx(0.64 + d->qpos[q]).epsilon(1e-9));
}

TEST_CASE("hammer: the scripted expert succeeds") {
  auto task = test::make("hammer");
  ExpertController expert(find_task("hammer")->expert);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, 1000 + seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps >= 45);
    CHECK(r.steps <= 100);
  }
}
