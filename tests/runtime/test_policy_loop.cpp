// The runtime's policy loop against the trainer: the same weights give the same actions (over random
// inputs and over a whole episode), the trainer's evaluation seeds, the arena plan, MuJoCo's sizes, and
// the fault rules.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "runtime/policy_loop_fixture.hpp"
#include "tdgr/control_loop.hpp"
#include "trainer/evaluate.hpp"

using namespace tdgr;
using tdgr::test::Arena64;

TEST_CASE("policy loop: the runtime's actions equal the trainer's over random inputs") {
  Learner learner(test::learner_config({512, 512, 512, 512}), 21);  // the paper's learner, fresh weights
  const test::LoadedPolicy policy(learner);
  const PolicyModel& model = policy.model;
  constexpr int n = 256;
  nn::Matrix<float> x(n, kInputDim), batch;
  Rng rng(5);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < kInputDim; ++c)
      x(r, c) = static_cast<float>(c < kObsDim ? rng.uniform(-1.5, 1.5) : 0.0);
  for (int r = 0; r < n; ++r) x(r, kObsDim + r % kNumTasks) = 1.0f;
  learner.predict(x, batch);  // the trainer's batched kernels
  const MlpView trainer = learner.view();
  std::vector<float> s1(trainer.scratch_floats()), s2(model.mlp.scratch_floats());
  double max_vs_view = 0, max_vs_batch = 0, max_abs = 0;
  for (int r = 0; r < n; ++r) {
    float a[kActionDim], b[kActionDim];
    mlp_forward(trainer, x.row(r).data(), a, s1.data());
    mlp_forward(model.mlp, x.row(r).data(), b, s2.data());
    for (int i = 0; i < kActionDim; ++i) {
      max_vs_view = std::max(max_vs_view, std::abs(double(a[i]) - b[i]));
      max_vs_batch = std::max(max_vs_batch, std::abs(double(batch(r, i)) - b[i]));
      max_abs = std::max(max_abs, std::abs(double(b[i])));
    }
  }
  MESSAGE("max |runtime - trainer view| " << max_vs_view << ", |runtime - trainer batch| " << max_vs_batch
                                          << " (outputs up to " << max_abs << ")");
  CHECK(max_vs_view == 0);  // one forward implementation, the same floats
  CHECK(max_vs_batch <= 1e-6);
}

TEST_CASE("policy loop: actions equal the trainer's PolicyController over a whole episode") {
  Learner learner(test::learner_config({64, 64}), 8);
  const test::LoadedPolicy policy(learner);
  LoopOptions lo;
  lo.latency_capacity = 256;
  test::LoopFixture f(policy.model, "push", lo);
  Task* task = f.task.get();
  std::vector<float> scratch(learner.view().scratch_floats());
  PolicyController trainer(learner.view(), scratch.data());
  task->reset(policy_episode_seed(1, "push", 0));
  double worst = 0;
  int steps = 0;
  for (; steps < 200 && !task->frozen(); ++steps) {
    double a[kActionDim], b[kActionDim];
    f.loop.act(*task, a);
    trainer.act(*task, b);
    for (int i = 0; i < kActionDim; ++i)
      worst = std::max(worst, std::abs(a[i] - std::clamp(b[i], -1.0, 1.0)));
    task->step(a);
  }
  CHECK(steps == 200);
  CHECK(worst <= 1e-6);
  CHECK(f.loop.faults().total() == 0);
}

TEST_CASE("policy loop: the trainer's evaluation seeds") {
  for (int t = 0; t < task_count(); ++t)
    for (int e : {0, 1, 99})
      CHECK(policy_episode_seed(3, task_entry(t).info.name, e) == eval_episode_seed(3, t, e));
}

TEST_CASE("policy loop: MuJoCo's data size computed from the model matches mj_makeData") {
  for (int t = 0; t < task_count(); ++t) {
    auto task = test::make(task_entry(t).info.name);
    const MujocoMemory mem = mujoco_memory(task->model());
    CAPTURE(task_entry(t).info.name);
    CHECK(mem.data_buffer_bytes == static_cast<std::size_t>(task->data()->nbuffer));
    CHECK(mem.stack_bytes == static_cast<std::size_t>(task->data()->nstack) * sizeof(mjtNum));
    CHECK(mem.model_bytes == sizeof(mjModel) + static_cast<std::size_t>(task->model()->nbuffer));
  }
}

TEST_CASE("policy loop: init refuses a small or misaligned arena and an unknown task") {
  const test::LoadedPolicy policy(test::fresh_policy_bytes({16}));
  const PolicyModel& model = policy.model;
  auto task = test::make("hammer");
  LoopOptions lo;
  lo.latency_capacity = 100;
  RunPlan plan = test::planned(model, *task, lo);
  Arena64 arena(plan.arena_bytes + 64);
  PolicyLoop loop;
  Status s = loop.init(model, *task, lo, arena.base, plan.arena_bytes - 1);
  CHECK(std::string(s.what()).find("this policy needs") != std::string::npos);
  s = loop.init(model, *task, lo, arena.base + 4, plan.arena_bytes);
  CHECK(std::string(s.what()).find("aligned") != std::string::npos);
  CHECK(loop.init(model, *task, lo, arena.base, plan.arena_bytes).ok());
  CHECK(loop.arena().high_water() == plan.arena_bytes);
  PolicyModel empty;
  CHECK(!plan_policy_run(empty, task->model(), lo, &plan).ok());
}

TEST_CASE("policy loop: a non-finite output is replaced by the last safe action and counted") {
  // Finite weights that overflow: 1e30 x 1e30 is infinite in float.
  Learner learner(test::learner_config({8}), 1);
  for (auto* p : learner.params()) p->value.setConstant(1e30f);
  const test::LoadedPolicy policy(learner);
  LoopOptions lo;
  lo.latency_capacity = 64;
  lo.max_steps = 10;
  test::LoopFixture f(policy.model, "push", lo);
  const EpisodeResult r = f.loop.run_episode(1);
  CHECK(r.steps == 10);
  CHECK(r.faults == 0);  // nothing non-finite reached the simulator
  CHECK(f.loop.faults().non_finite_action == 10);
  CHECK(!f.task->frozen());
  const LatencySummary lat = f.loop.policy_latency();
  CHECK(lat.count == 10);
  CHECK(lat.p50_us <= lat.p99_us);
  CHECK(lat.p99_us <= lat.max_us);
}

TEST_CASE("policy loop: latency percentiles and deadline misses") {
  const test::LoadedPolicy policy(test::fresh_policy_bytes({16}));
  const PolicyModel& model = policy.model;
  LoopOptions lo;
  lo.latency_capacity = 50;  // fewer than the steps: the ring keeps the newest
  lo.max_steps = 40;
  lo.stop_at_success = false;
  lo.deadline_s = 1e-9;  // every step misses
  test::LoopFixture f(model, "window-close", lo);
  PolicyLoop& loop = f.loop;
  loop.run_episode(1);
  loop.run_episode(2);
  const LatencySummary p = loop.policy_latency();
  CHECK(p.total == 80);
  CHECK(p.count == 50);
  CHECK(p.deadline_misses == 80);
  CHECK(loop.faults().deadline_misses == 80);
  CHECK(p.p50_us > 0);
  CHECK(p.p50_us <= p.p999_us);
  CHECK(p.p999_us <= p.max_us);
  CHECK(loop.step_latency().p50_us >= p.p50_us * 0.5);
  CHECK(std::abs(loop.deadline_s() - 1e-9) < 1e-12);
  LoopOptions period;
  REQUIRE(loop.init(model, *f.task, period, f.arena.base, f.plan.arena_bytes).ok() == false);  // bigger rings
  period.latency_capacity = 50;
  REQUIRE(loop.init(model, *f.task, period, f.arena.base, f.plan.arena_bytes).ok());
  CHECK(std::abs(loop.deadline_s() - 0.0125) < 1e-9);  // the control period: 5 x 2.5 ms
}

TEST_CASE("policy loop: realtime pacing runs one step per control period") {
  const test::LoadedPolicy policy(test::fresh_policy_bytes({16}));
  LoopOptions lo;
  lo.latency_capacity = 16;
  lo.max_steps = 8;
  lo.stop_at_success = false;
  lo.realtime = true;
  test::LoopFixture f(policy.model, "push", lo);
  PolicyLoop& loop = f.loop;
  const auto t0 = std::chrono::steady_clock::now();
  CHECK(loop.run_episode(1).steps == 8);
  const double s_elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s_elapsed >= 7 * 0.0125 * 0.99);  // 7 waits between 8 steps (plus the reset before them)
  CHECK(loop.faults().overruns <= 1);
}

TEST_CASE("policy loop: realtime spinning and warming the weights change the timing, not the actions") {
  const test::LoadedPolicy policy(test::fresh_policy_bytes({64, 64}, 8));
  CHECK(mlp_touch(policy.model.mlp) > 0);  // it reads the weights (random ones are not all zero bytes)
  auto actions = [&](bool realtime) {
    LoopOptions lo;
    lo.max_steps = 6;
    lo.stop_at_success = false;
    lo.latency_capacity = 16;
    lo.realtime = realtime;
    lo.spin_s = 1e-3;
    lo.warm_weights = realtime;
    test::LoopFixture f(policy.model, "push", lo);
    const EpisodeResult r = f.loop.run_episode(11);
    const double* o = f.task->observation();
    std::vector<double> out(o, o + kObsDim);  // the state it ended in
    out.push_back(r.steps);
    for (int i = 0; i < kActionDim; ++i) out.push_back(f.loop.last_output()[i]);
    return out;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> paced = actions(true);
  const double s_elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(paced == actions(false));  // bit for bit
  CHECK(s_elapsed >= 5 * 0.0125 * 0.99);
}
