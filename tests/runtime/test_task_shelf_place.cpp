#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("shelf-place: observation layout, reset ranges, shelf and goal") {
  auto task = test::make("shelf-place-v2");
  const int shelf = test::body_id(*task, "shelf");
  const int goal_site = test::site_id(*task, "goal");
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    task->reset(seed);
    const double* o = task->observation();
    const Vec3 block = test::obs3(*task, 4), goal = test::obs3(*task, 36);
    CHECK(block[0] >= -0.1);
    CHECK(block[0] <= 0.1);
    CHECK(block[1] >= 0.5);
    CHECK(block[1] <= 0.6);
    CHECK(block[2] == doctest::Approx(0.02));
    CHECK(goal[0] >= -0.1);
    CHECK(goal[0] <= 0.1);
    CHECK(goal[1] >= 0.8);
    CHECK(goal[1] <= 0.9);
    CHECK(goal[2] >= 0.299);
    CHECK(goal[2] <= 0.301);
    CHECK(xy_dist(block, goal) >= 0.1);
    for (int i = 0; i < 3; ++i) {
      CHECK(o[36 + i] == task->goal()[i]);
      // the static shelf stands on the table under the goal; its goal site marks the goal
      CHECK(task->data()->xpos[3 * shelf + i] == doctest::Approx(goal[i] - (i == 2 ? 0.3 : 0.0)));
      CHECK(task->data()->site_xpos[3 * goal_site + i] == doctest::Approx(goal[i]));
    }
    // the block cannot rotate: scipy-order identity quaternion (0, 0, 0, 1)
    CHECK(o[7] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[8] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[9] == doctest::Approx(0).epsilon(1e-6));
    CHECK(o[10] == doctest::Approx(1).epsilon(1e-6));
    for (int i = 11; i < 18; ++i) CHECK(o[i] == 0.0);       // no second object
    for (int i = 0; i < 18; ++i) CHECK(o[18 + i] == o[i]);  // previous frame = current at reset
  }
}

TEST_CASE("shelf-place: success fires at 0.07 from the goal and not before") {
  auto task = test::make("shelf-place");
  task->reset(5);
  const int q = test::joint_qpos(*task, "objjoint");
  const Vec3 g = task->goal();
  mjData* d = task->data();
  d->qpos[q + 0] = g[0];
  d->qpos[q + 1] = g[1] - 0.071;
  d->qpos[q + 2] = g[2];
  test::forward(*task);
  CHECK_FALSE(task->success());
  d->qpos[q + 1] = g[1] - 0.069;
  test::forward(*task);
  CHECK(task->success());
  // a block resting on the upper board (centre 0.03 below the goal) counts
  d->qpos[q + 1] = g[1];
  d->qpos[q + 2] = g[2] - 0.03;
  test::forward(*task);
  CHECK(task->success());
}

TEST_CASE("shelf-place: the expert lifts the block onto the shelf") {
  auto task = test::make("shelf-place");
  ExpertController expert(task_entry(task->info().index).expert);
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const EpisodeResult r = run_episode(*task, expert, seed);
    CHECK(r.success);
    CHECK(r.faults == 0);
    CHECK(r.steps >= 60);
    CHECK(r.steps <= 130);
    // it ends holding the block above the upper board (top at z 0.25)
    CHECK(task->observation()[6] > 0.27);
  }
}
