// Step semantics shared by every task (cw10-tasks.md §1.2) and fault handling.
#include <cmath>
#include <limits>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

TEST_CASE("step: actions are clipped, the mocap moves 0.01 per unit and stays in the hand bounds") {
  auto task = test::make("push");
  task->reset(1);
  const int mocap = task->model()->body_mocapid[test::body_id(*task, "mocap")];
  const double* m = task->data()->mocap_pos + 3 * mocap;
  const Vec3 start{m[0], m[1], m[2]};
  const double a[4] = {5.0, -0.5, 0.25, 1.0};
  task->step(a);
  CHECK(m[0] == doctest::Approx(start[0] + 0.01));  // 5 clipped to 1
  CHECK(m[1] == doctest::Approx(start[1] - 0.005));
  CHECK(m[2] == doctest::Approx(start[2] + 0.0025));
  CHECK(task->data()->ctrl[0] == 1.0);  // gripper (a3, -a3), a3 clipped
  CHECK(task->data()->ctrl[1] == -1.0);
  const double up[4] = {0, 0, 1, 0};
  for (int i = 0; i < 60; ++i) task->step(up);
  CHECK(m[2] == doctest::Approx(task->info().hand_high[2]));
  CHECK(task->steps() == 61);
  // previous-frame half holds the frame before the last step
  const double before = task->observation()[0];
  const double right[4] = {1, 0, 0, 0};
  task->step(right);
  CHECK(task->observation()[18] == before);
}

TEST_CASE("step: a non-finite action is rejected without simulating") {
  auto task = test::make("push");
  task->reset(2);
  const double t0 = task->data()->time;
  const double bad[4] = {0, std::numeric_limits<double>::quiet_NaN(), 0, 0};
  const StepResult r = task->step(bad);
  CHECK(r.faults == kFaultNonFiniteAction);
  CHECK_FALSE(r.success);
  CHECK(task->data()->time == t0);
  CHECK(task->steps() == 0);
  const double inf[4] = {0, 0, 0, std::numeric_limits<double>::infinity()};
  CHECK(task->step(inf).faults == kFaultNonFiniteAction);
  const double ok[4] = {0, 0, 0, 0};
  CHECK(task->step(ok).faults == 0);
  CHECK(task->steps() == 1);
}

TEST_CASE("step: a MuJoCo warning freezes the episode until the next reset") {
  auto task = test::make("push");
  task->reset(3);
  // A NaN velocity makes MuJoCo warn (bad qvel) and reset itself inside mj_step.
  task->data()->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  const double obs_before = task->observation()[0];
  const double a[4] = {0, 0, 0, 0};
  const StepResult r = task->step(a);
  CHECK(r.faults != 0);
  CHECK(task->frozen());
  CHECK(task->observation()[0] == obs_before);
  CHECK(task->step(a).faults == kFaultFrozen);
  CHECK_FALSE(task->success());
  task->reset(3);
  CHECK_FALSE(task->frozen());
  CHECK(task->step(a).faults == 0);
}

TEST_CASE("learner input: 39 observation numbers then the task's one-hot") {
  auto task = test::make("shelf-place-v2");
  task->reset(4);
  float in[kInputDim];
  task->learner_input(in);
  for (int i = 0; i < kObsDim; ++i) CHECK(in[i] == static_cast<float>(task->observation()[i]));
  for (int i = 0; i < kNumTasks; ++i) CHECK(in[kObsDim + i] == (i == 7 ? 1.0f : 0.0f));
}

TEST_CASE("reset obs: fresh starts prev = current, metaworld carries the previous episode's last frame") {
  auto fresh = test::make("push-wall"), mw = test::make("push-wall"), twin = test::make("push-wall");
  mw->set_reset_obs(ResetObs::metaworld);
  twin->set_reset_obs(ResetObs::metaworld);
  fresh->reset(3);
  for (int i = 0; i < kFrameDim; ++i) CHECK(fresh->observation()[kFrameDim + i] == fresh->observation()[i]);

  // a brand-new object: the frame of its scene's defaults, not the placed episode's
  mw->reset(3);
  std::array<double, kFrameDim> construction{};
  for (int i = 0; i < kFrameDim; ++i) construction[i] = mw->observation()[kFrameDim + i];
  for (int i = 0; i < kFrameDim; ++i) CHECK(mw->observation()[i] == fresh->observation()[i]);  // same episode
  CHECK(construction != std::array<double, kFrameDim>{});
  bool differs = false;
  for (int i = 0; i < kFrameDim; ++i) differs |= construction[i] != mw->observation()[i];
  CHECK(differs);
  CHECK(mw->observation()[2 * kFrameDim] == fresh->observation()[2 * kFrameDim]);  // the goal

  const double a[4] = {0.3, -0.7, 0.5, 1.0};
  for (int s = 0; s < 25; ++s) mw->step(a);
  std::array<double, kFrameDim> last{};
  for (int i = 0; i < kFrameDim; ++i) last[i] = mw->observation()[i];
  mw->reset(4);
  for (int i = 0; i < kFrameDim; ++i) CHECK(mw->observation()[kFrameDim + i] == last[i]);
  // the next step's previous frame is the reset's current frame, as in fresh mode
  const double first = mw->observation()[0];
  mw->step(a);
  CHECK(mw->observation()[kFrameDim] == first);

  // forgetting makes the next episode start as on a brand-new object; the same sequence, the same bits
  mw->forget_previous_episode();
  mw->reset(9);
  twin->reset(9);
  for (int i = 0; i < kObsDim; ++i) CHECK(mw->observation()[i] == twin->observation()[i]);
  for (int i = 0; i < kFrameDim; ++i) CHECK(mw->observation()[kFrameDim + i] == construction[i]);

  ResetObs parsed = ResetObs::fresh;
  CHECK(parse_reset_obs("metaworld", &parsed));
  CHECK(parsed == ResetObs::metaworld);
  CHECK_FALSE(parse_reset_obs("stale", &parsed));
  CHECK(std::string(reset_obs_name(ResetObs::fresh)) == "fresh");
}
