#include <cmath>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("hammer: observation layout, reset ranges and goal") {
  auto task = test::make("hammer-v2");
  const int hammer = test::body_id(*task, "hammer");
  test::for_each_reset(*task, 100, [&](const double* o) {  // a hammer reset costs ~6 ms
    const Vec3 h = test::obs3(*task, 4);
    test::check_between(h[0], -0.1, 0.1);
    test::check_between(h[1], 0.4, 0.5);
    CHECK(h[2] == 0.0);  // written at table height; it pops up on the first steps
    // MuJoCo body quaternion, w first: the settled hammer is nearly level (tilted a little about y)
    for (int i = 0; i < 4; ++i) CHECK(o[7 + i] == task->data()->xquat[4 * hammer + i]);
    CHECK(o[7] > 0.99);
    CHECK(std::fabs(o[8]) < 0.01);
    CHECK(std::fabs(o[10]) < 0.01);
    // the nail at q = 0 and its identity quaternion
    test::check_values(o + 11, {0.24, 0.64, 0.11});
    test::check_values(o + 14, {1, 0, 0, 0}, true);
    test::check_values(o + 36, {0.24, 0.74, 0.11}, true);  // constant goal
  });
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
  test::check_joint_success_edge(*task, "NailSlideJoint", 0.0899, 0.0901);
  // obj2 follows the nail body
  const int q = test::joint_qpos(*task, "NailSlideJoint");
  mjData* d = task->data();
  d->qpos[q] = 0.05;
  const double a[4] = {0, 0, 0, 0};
  task->step(a);
  CHECK(task->observation()[12] == doctest::Approx(0.64 + d->qpos[q]).epsilon(1e-9));
}
