// Replay bookkeeping: the budget, t-DGR's window layout over a replayed trajectory, the window data,
// and the window generator's checkpoint state.
#include <doctest/doctest.h>

#include <algorithm>
#include <set>

#include "tdgr/task.hpp"
#include "trainer/diffusion/mlp_denoiser.hpp"
#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/replay_plan.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/replay/windows.hpp"
#include "trainer/samples.hpp"

using namespace tdgr;

namespace {
Dataset toy_dataset(const std::vector<int>& lengths) {
  Dataset ds;
  ds.tasks = {"hammer", "push-wall"};
  int i = 0;
  for (int L : lengths) {
    Trajectory t;
    t.task = i % 2 ? "push-wall" : "hammer";
    t.length = L;
    for (int k = 0; k < L; ++k)
      for (int c = 0; c < kObsDim; ++c) t.observations.push_back(0.001f * (1000 * i + 10 * k) + 0.0001f * c);
    t.actions.assign(static_cast<size_t>(L) * kActionDim, 0.0f);
    t.final_observation.assign(kObsDim, 0.0f);
    ds.trajectories.push_back(t);
    ++i;
  }
  return ds;
}
}  // namespace

TEST_CASE("replay budget: n = ceil(r |D| / (1 - r)), shared equally") {
  CHECK(replay_samples(0.9, 10) == 90);
  CHECK(replay_samples(0.5, 7) == 7);
  CHECK(replay_samples(0.8, 3) == 12);
  CHECK(replay_samples_per_task(0.9, 10, 4) == 23);
  CHECK(replay_samples_per_task(0.9, 10, 0) == 0);
  CHECK_THROWS(replay_samples(1.0, 10));
}

TEST_CASE("t-DGR windows cover every timestep of a trajectory exactly once") {
  for (int L : {1, 5, 15, 16, 17, 31, 32, 33, 81, 189}) {
    const auto slots = trajectory_windows(L, 16);
    std::vector<int> hits(static_cast<size_t>(L), 0);
    for (const WindowSlot& w : slots) {
      CHECK(w.start >= 0);
      CHECK(w.from >= 0);
      CHECK(w.upto <= 16);
      CHECK(w.from < w.upto);
      for (int h = w.from; h < w.upto; ++h) ++hits[static_cast<size_t>(w.start + h)];
    }
    for (int t = 0; t < L; ++t) CHECK_MESSAGE(hits[static_cast<size_t>(t)] == 1, "L " << L << " t " << t);
    CHECK(static_cast<int>(slots.size()) == (L + 15) / 16);
  }
  const auto s81 = trajectory_windows(81, 16);
  CHECK(s81.back().start == 65);
  CHECK(s81.back().from == 15);
}

TEST_CASE("windows: every start of every trajectory, channel-major") {
  const Dataset ds = toy_dataset({20, 16, 5});
  const WindowSet w = make_windows(ds, {0, 1, 2}, 16);
  REQUIRE(w.size() == 5 + 1 + 1);
  CHECK(w.x.cols() == kObsDim * 16);
  CHECK(w.start[4] == 4);
  CHECK(w.task[5] == 1);
  CHECK(w.cond(5, 1) == 1.0f);
  CHECK(w.cond(5, 0) == 0.0f);
  // window 3 of trajectory 0: frame h is observation 3 + h
  for (int c : {0, 7, 38})
    for (int h : {0, 9, 15})
      CHECK(w.x(3, c * 16 + h) == ds.trajectories[0].observations[(3 + h) * kObsDim + c]);
  // the short trajectory is padded with its last state
  CHECK(w.x(6, 2 * 16 + 15) == ds.trajectories[2].observations[4 * kObsDim + 2]);
  const WindowSet probe = select_task_windows(w, 0, 3);
  CHECK(probe.size() == 3);
  for (int t : probe.task) CHECK(t == 0);
  nn::Matrix<float> inputs(4, kInputDim);
  window_frames_to_inputs(w, 3, 12, 16, inputs, 0);
  CHECK(inputs(0, 0) == ds.trajectories[0].observations[15 * kObsDim]);
  CHECK(inputs(3, kObsDim) == 1.0f);
}

TEST_CASE("window source: real windows read from their trajectories, then stored rows, as if stored") {
  const Dataset ds = toy_dataset({20, 16, 5, 23});
  WindowSet generated = make_windows(ds, {3}, 16);  // stands in for generated windows
  for (size_t i = 0; i < generated.start.size(); ++i) generated.start[i] = 40.0 + static_cast<double>(i);
  generated.x *= 0.5f;
  WindowSet stored = make_windows(ds, {0, 1, 2}, 16);
  append_windows(stored, generated);
  WindowSource source(ds, {0, 1, 2}, 16);
  source.append(generated);
  REQUIRE(source.size() == stored.size());
  std::vector<float> x(static_cast<size_t>(kObsDim) * 16);
  for (Eigen::Index i = 0; i < stored.size(); ++i) {
    source.copy_window(i, x.data());
    CHECK_MESSAGE(std::equal(x.begin(), x.end(), stored.x.row(i).data()), "row " << i);
    CHECK(source.task(i) == stored.task[static_cast<size_t>(i)]);
    CHECK(source.start(i) == stored.start[static_cast<size_t>(i)]);
  }
  CHECK_THROWS(source.append(generated));  // one stored set

  // training from the source is training from the stored rows, bit for bit (standardised per batch)
  GeneratorTraining gt;
  gt.diffusion.timesteps = 50;
  gt.batch_size = 5;
  gt.standardize = true;
  WindowGenerator a = make_unet_generator("tiny", 16, true, gt, 3),
                  b = make_unet_generator("tiny", 16, true, gt, 3);
  a.record_real(ds, {0, 1, 2, 3});
  b.record_real(ds, {0, 1, 2, 3});
  CHECK(a.train(stored, 7, 11, nullptr) == b.train(source, 7, 11, nullptr));
  const ModelState sa = a.save_state("generator"), sb = b.save_state("generator");
  REQUIRE(sa.params.size() == sb.params.size());
  for (size_t i = 0; i < sa.params.size(); ++i) CHECK(sa.params[i].data == sb.params[i].data);
}

TEST_CASE("window generator: lengths, sampling and a checkpoint round trip") {
  const Dataset ds = toy_dataset({20, 18, 24});
  GeneratorTraining gt;
  gt.diffusion.timesteps = 50;
  gt.batch_size = 4;
  WindowGenerator g = make_unet_generator("tiny", 16, true, gt, 3);
  CHECK(g.seen_tasks().empty());
  g.record_real(ds, {0, 1, 2});
  CHECK(g.max_length(0) == 24);
  CHECK(g.max_length(1) == 18);
  CHECK(g.seen_tasks() == std::vector<int>{0, 1});
  const WindowSet w = make_windows(ds, {0, 1, 2}, 16);
  g.train(w, 6, 11, nullptr);
  CHECK(g.steps() == 6);
  diffusion::SampleOptions so;
  so.sampler = diffusion::Sampler::DDIM;
  so.ddim_steps = 5;
  so.seed = 9;
  const WindowSet a = g.sample({0, 1, 1}, {0, 2, 3}, so);
  CHECK(a.size() == 3);
  CHECK(a.x.cwiseAbs().maxCoeff() <= 1.0f);  // x0 is clamped to [-1, 1]
  CHECK(a.start[2] == 3);

  const ModelState st = g.save_state("generator");
  WindowGenerator h = make_unet_generator("tiny", 16, true, gt, 99);
  h.load_state(st, "test");
  CHECK(h.max_length(0) == 24);
  CHECK(h.steps() == 6);
  const WindowSet b = h.sample({0, 1, 1}, {0, 2, 3}, so);
  CHECK((a.x.array() == b.x.array()).all());
  // a DGR generator's parameters do not fit a t-DGR state
  WindowGenerator dgr = make_unet_generator("tiny", 16, false, gt, 3);
  CHECK_THROWS_WITH_AS(dgr.load_state(st, "ck.tdgrc"), doctest::Contains("ck.tdgrc: model 'generator'"),
                       std::runtime_error);
}

TEST_CASE("a one-state window generator with an MLP denoiser (CRIL's start states)") {
  const Dataset ds = toy_dataset({3, 4});
  diffusion::MlpDenoiserConfig mc;
  mc.hidden = {16, 16};
  auto net = std::make_unique<diffusion::MlpDenoiser<float>>(mc);
  Rng rng(5);
  net->init(rng);
  GeneratorTraining gt;
  gt.diffusion.timesteps = 20;
  WindowGenerator g(std::move(net), gt);
  CHECK(g.horizon() == 1);
  CHECK_FALSE(g.time_conditioned());
  g.train(make_windows(ds, {0, 1}, 1), 3, 1, nullptr);
  diffusion::SampleOptions so;
  const WindowSet s = g.sample({1, 0}, {}, so);
  CHECK(s.x.rows() == 2);
  CHECK(s.x.cols() == kObsDim);
}

TEST_CASE("replay plan: t-DGR whole trajectories, DGR i.i.d. windows") {
  const Dataset ds = toy_dataset({20, 18, 24});
  GeneratorTraining gt;
  gt.diffusion.timesteps = 20;
  WindowGenerator t = make_unet_generator("tiny", 16, true, gt, 3);
  t.record_real(ds, {0, 1, 2});  // hammer L = 24, push-wall L = 18
  const ReplayPlan p = plan_replay(t, {0, 1}, 40);
  // hammer: ceil(40 / 24) = 2 trajectories of 2 windows; push-wall: ceil(40 / 18) = 3 of 2 windows
  CHECK(p.slots.size() == 10);
  CHECK(p.starts.size() == 10);
  CHECK(p.states() == 2 * 24 + 3 * 18);
  CHECK(std::count(p.tasks.begin(), p.tasks.end(), 0) == 4);
  CHECK(p.starts[0] == 0);
  CHECK(p.starts[1] == 8);  // moved back to end at 23
  CHECK(p.slots[1].from == 8);

  diffusion::SampleOptions so;
  so.sampler = diffusion::Sampler::DDIM;
  so.ddim_steps = 2;
  const WindowSet g = t.sample(p.tasks, p.starts, so);
  const nn::Matrix<float> in = planned_inputs(g, p);
  CHECK(in.rows() == p.states());
  // row 16 is the second window's frame 8 (timestep 16) of the first hammer trajectory
  for (int c = 0; c < kObsDim; ++c) CHECK(in(16, c) == g.x(1, c * 16 + 8));
  // written after a stage's real pairs, as the trainer does: the same rows, the real ones untouched
  const std::vector<int> own = {1, 2};
  const Eigen::Index real = count_samples(ds, own);
  SampleSet joined = make_samples(ds, own, p.states());
  const SampleSet real_only = make_samples(ds, own);
  CHECK(joined.size() == real + p.states());
  CHECK((joined.inputs.bottomRows(p.states()).array() == 0.0f).all());
  write_planned_inputs(g, p, joined.inputs, real);
  CHECK(joined.inputs.bottomRows(p.states()) == in);
  CHECK(joined.inputs.topRows(real) == real_only.inputs);
  CHECK(joined.targets.topRows(real) == real_only.targets);
  CHECK_THROWS_AS(write_planned_inputs(g, p, joined.inputs, real + 1), std::logic_error);

  WindowGenerator d = make_unet_generator("tiny", 16, false, gt, 3);
  d.record_real(ds, {0, 1, 2});
  const ReplayPlan q = plan_replay(d, {0, 1}, 40);
  CHECK(q.slots.size() == 6);  // ceil(40 / 16) = 3 per task
  CHECK(q.starts.empty());
  CHECK(q.states() == 6 * 16);
  CHECK_THROWS_AS(planned_inputs(g, q), std::logic_error);
}
