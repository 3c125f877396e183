// The replay-fidelity measures on real expert trajectories: a generator that replays the mean window
// at every timestep is caught (spread near 0, coverage far above its floor), real windows of other
// episodes pass; the per-task standardisation of generator windows; the oracle replay.
#include <doctest/doctest.h>

#include <cmath>
#include <map>

#include "tdgr/task.hpp"
#include "trainer/collect.hpp"
#include "trainer/replay/oracle_replay.hpp"
#include "trainer/replay/replay_fidelity.hpp"
#include "trainer/replay/spread_anchor.hpp"
#include "trainer/replay/task_standardizer.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/stream.hpp"

using namespace tdgr;

namespace {
const Dataset& demos(std::uint64_t seed) {
  static std::map<std::uint64_t, Dataset> cache;
  auto it = cache.find(seed);
  if (it != cache.end()) return it->second;
  CollectOptions co;
  co.tasks = {"push-wall", "push"};
  co.per_task = 12;
  co.seed = seed;
  co.threads = 2;
  return cache[seed] = collect_demonstrations(co, nullptr);
}
constexpr int kPushWall = 1;

// Every window replaced by the mean of the held-out windows at its start: a collapsed generator.
WindowSet mean_windows(const WindowSet& real) {
  WindowSet g = real;
  for (Eigen::Index i = 0; i < real.size(); ++i) {
    Eigen::RowVectorXf m = Eigen::RowVectorXf::Zero(real.x.cols());
    int n = 0;
    for (Eigen::Index j = 0; j < real.size(); ++j)
      if (real.start[j] == real.start[i]) {
        m += real.x.row(j);
        ++n;
      }
    g.x.row(i) = m / static_cast<float>(n);
  }
  return g;
}
}  // namespace

TEST_CASE("replay fidelity: a mean-window generator is caught, real episodes pass") {
  const FidelityProbe p = make_fidelity_probe(demos(101), demos(1), kPushWall, 16, 12, 8);
  REQUIRE(p.held_out.size() > 12);
  CHECK(p.training.size() == p.held_out.size());

  const TaskFidelity collapsed = measure_fidelity(p, mean_windows(p.held_out), true);
  CHECK(collapsed.spread_ratio < 0.01);
  // Real windows of other episodes (a perfect generator): the data's own spread, at the floor.
  const TaskFidelity real = measure_fidelity(p, p.training, true);
  CHECK(real.spread_ratio > 0.6);
  CHECK(real.spread_ratio < 1.6);
  CHECK(real.coverage == doctest::Approx(real.coverage_floor));
  CHECK(real.channel_distance < 0.5);
  // The mean is close to every window on average (precision) but cannot cover the episodes' variety;
  // measured against windows it was not fitted to (the training set), it sits well above the floor.
  FidelityProbe other = p;
  other.held_out = p.training;
  const TaskFidelity collapsed_other = measure_fidelity(other, mean_windows(p.held_out), true);
  CHECK(collapsed_other.spread_ratio < 0.01);
  CHECK(collapsed_other.coverage > 1.2 * collapsed_other.coverage_floor);
  // Noise on top of the mean has spread but lands nowhere real: precision far above its floor.
  WindowSet noisy = mean_windows(p.held_out);
  Rng rng(5);
  for (Eigen::Index i = 0; i < noisy.x.size(); ++i) noisy.x.data()[i] += 0.05f * (rng.uniform() - 0.5f);
  const TaskFidelity n = measure_fidelity(p, noisy, true);
  CHECK(n.precision > 1.5 * n.precision_floor);
  // Untimed (DGR): spreads pooled over the whole set; the real episodes still pass.
  CHECK(measure_fidelity(p, p.training, false).spread_ratio == doctest::Approx(1.0).epsilon(0.3));
  CHECK_THROWS(measure_fidelity(p, select_task_windows(p.training, kPushWall, 3), true));
}

TEST_CASE("task standardiser: fitted once per task from real states, decode inverts encode") {
  const Dataset& ds = demos(1);
  TaskStandardizer st;
  std::vector<int> push_wall, push;
  const std::vector<int> ti = trajectory_task_indices(ds);
  for (size_t i = 0; i < ti.size(); ++i)
    (ti[i] == kPushWall ? push_wall : push).push_back(static_cast<int>(i));
  st.fit_new_tasks(ds, push_wall);
  CHECK(st.fitted(kPushWall));
  CHECK_FALSE(st.fitted(6));
  const WindowSet w = make_windows(ds, push_wall, 16);
  WindowSet z = w;
  st.encode(z);
  // every channel that varies has unit spread over the task's states; constant ones are 0
  for (int c : {0, 1, 2, 4, 5}) {
    double m = 0, v = 0;
    const Eigen::Index n = z.size();
    for (Eigen::Index i = 0; i < n; ++i) m += z.x(i, c * 16) / n;
    for (Eigen::Index i = 0; i < n; ++i) v += (z.x(i, c * 16) - m) * (z.x(i, c * 16) - m) / n;
    CHECK(std::sqrt(v) == doctest::Approx(1.0).epsilon(0.25));
  }
  CHECK(z.x.col(11 * 16).cwiseAbs().maxCoeff() < 1e-3f);  // push-wall has no second object
  st.decode(z);
  CHECK((z.x - w.x).cwiseAbs().maxCoeff() < 1e-5f);
  // a later sight of the task does not refit it
  const nn::Matrix<float> before = st.mean();
  st.fit_new_tasks(ds, {push_wall[0]});
  CHECK((st.mean().array() == before.array()).all());
  // an unfitted task's windows are refused
  WindowSet other = make_windows(ds, push, 16);
  CHECK_THROWS(st.encode(other));
  // a checkpoint's values are checked
  nn::Matrix<float> bad_scale = st.scale();
  bad_scale(kPushWall, 3) = 0.001f;
  CHECK_THROWS_WITH(st.set(st.mean(), bad_scale, "ckpt"), doctest::Contains("task 1, channel 3"));
}

namespace {
// A tiny standardising generator's training settings, and the generator fitted to every trajectory of
// demos(1) and trained for 4 steps; a 4-step DDIM sampler.
GeneratorTraining tiny_training(bool anchor_spread) {
  GeneratorTraining gt;
  gt.diffusion.timesteps = 50;
  gt.diffusion.clip_range = 5;
  gt.batch_size = 8;
  gt.standardize = true;
  gt.anchor_spread = anchor_spread;
  return gt;
}
WindowGenerator trained_tiny(const GeneratorTraining& gt) {
  const Dataset& ds = demos(1);
  WindowGenerator g = make_unet_generator("tiny", 16, true, gt, 3);
  std::vector<int> all(ds.trajectories.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  g.record_real(ds, all);
  g.train(make_windows(ds, all, 16), 4, 11, nullptr);
  return g;
}
diffusion::SampleOptions ddim4() {
  diffusion::SampleOptions so;
  so.sampler = diffusion::Sampler::DDIM;
  so.ddim_steps = 4;
  so.seed = 9;
  return so;
}
}  // namespace

TEST_CASE("window generator: standardised windows train, sample in raw units and round-trip") {
  const GeneratorTraining gt = tiny_training(false);
  WindowGenerator g = trained_tiny(gt);
  CHECK(g.standardizer().fitted(kPushWall));
  const diffusion::SampleOptions so = ddim4();
  const WindowSet a = g.sample({kPushWall, 6}, {0, 8}, so);
  // decoded: within 5 scales of the task's mean
  for (int c = 0; c < kObsDim; ++c)
    CHECK(std::abs(a.x(0, c * 16) - g.standardizer().mean()(kPushWall, c)) <=
          5.001f * g.standardizer().scale()(kPushWall, c));
  const ModelState st = g.save_state("generator");
  WindowGenerator h = make_unet_generator("tiny", 16, true, gt, 99);
  h.load_state(st, "test");
  CHECK((h.sample({kPushWall, 6}, {0, 8}, so).x.array() == a.x.array()).all());
  // a standardising generator refuses a state without its standardisation, and the other way round
  GeneratorTraining raw = gt;
  raw.standardize = false;
  WindowGenerator r = make_unet_generator("tiny", 16, true, raw, 3);
  CHECK_THROWS_WITH(r.load_state(st, "ckpt"), doctest::Contains("buffers"));
}

TEST_CASE("oracle replay: whole real trajectories of earlier stages, at least the share a task") {
  const Dataset& ds = demos(1);
  std::vector<Stage> stages(3);
  const std::vector<int> ti = trajectory_task_indices(ds);
  for (size_t i = 0; i < ti.size(); ++i)
    stages[ti[i] == kPushWall ? 0 : 1].trajectories.push_back(static_cast<int>(i));
  const nn::Matrix<float> in = oracle_replay_inputs(ds, stages, 2, {kPushWall, 6}, 500, 7);
  long long pw = 0, push = 0;
  for (Eigen::Index r = 0; r < in.rows(); ++r) {
    CHECK(in.row(r).tail(kNumTasks).sum() == 1.0f);
    (in(r, kObsDim + kPushWall) == 1.0f ? pw : push) += 1;
  }
  CHECK(pw >= 500);
  CHECK(push >= 500);
  CHECK(pw < 500 + 200);  // whole trajectories, no more than one too many
  // the first row of the replay is the first state of a real trajectory
  bool is_start = false;
  for (int t : stages[0].trajectories)
    is_start |= in(0, 0) == ds.trajectories[static_cast<size_t>(t)].observations[0];
  CHECK(is_start);
  CHECK((oracle_replay_inputs(ds, stages, 2, {kPushWall, 6}, 500, 7).array() == in.array()).all());
  // the current stage's data is not replayed: push is not before stage 1
  CHECK_THROWS_WITH(oracle_replay_inputs(ds, stages, 1, {6}, 10, 7),
                    doctest::Contains("no stored trajectory"));
}

namespace {
// Each window's deviation from the mean of the windows at its start (its task's), times `factor`.
WindowSet shrunk(const WindowSet& real, float factor) {
  const WindowSet m = mean_windows(real);
  WindowSet s = real;
  s.x = m.x + factor * (real.x - m.x);
  return s;
}
}  // namespace

TEST_CASE("spread anchor: a shrunk replay gets the data's variety back, a mean window stays the mean") {
  const Dataset& ds = demos(1);
  std::vector<int> push_wall;
  const std::vector<int> ti = trajectory_task_indices(ds);
  for (size_t i = 0; i < ti.size(); ++i)
    if (ti[i] == kPushWall) push_wall.push_back(static_cast<int>(i));
  SpreadAnchor anchor;
  anchor.fit_new_tasks(ds, {push_wall[0]});  // one trajectory has no within-timestep spread: not fitted
  CHECK_FALSE(anchor.fitted(kPushWall));
  anchor.fit_new_tasks(ds, push_wall);
  CHECK(anchor.fitted(kPushWall));
  CHECK_FALSE(anchor.fitted(6));
  CHECK(anchor.within()(kPushWall, 4) > 0.005f);  // the puck's x varies between episodes
  CHECK(anchor.within()(kPushWall, 4) < anchor.pooled()(kPushWall, 4));  // and more over a trajectory

  const FidelityProbe p = make_fidelity_probe(demos(101), ds, kPushWall, 16, 12, 8);
  const double real = measure_fidelity(p, p.training, true).spread_ratio;
  WindowSet w = shrunk(p.training, 0.3f);
  CHECK(measure_fidelity(p, w, true).spread_ratio == doctest::Approx(0.3 * real).epsilon(0.01));
  const WindowSet means = mean_windows(w);
  anchor.apply(w, true);
  CHECK(measure_fidelity(p, w, true).spread_ratio == doctest::Approx(real).epsilon(0.1));
  CHECK((mean_windows(w).x - means.x).cwiseAbs().maxCoeff() < 1e-5f);  // the behaviour is the generator's
  // the gain is bounded: a nearly collapsed replay is not blown up from its rounding noise
  WindowSet nearly = shrunk(p.training, 0.01f);
  anchor.apply(nearly, true);
  CHECK(measure_fidelity(p, nearly, true).spread_ratio == doctest::Approx(0.04 * real).epsilon(0.05));
  // a replay of the mean window has no variety to rescale: the anchor cannot make the collapse pass
  WindowSet collapsed = mean_windows(p.held_out);
  anchor.apply(collapsed, true);
  CHECK(measure_fidelity(p, collapsed, true).spread_ratio < 0.01);
  // untimed (DGR): the pooled spread is the target, every window one group
  WindowSet pooled = p.training;
  pooled.x = pooled.x.rowwise() - pooled.x.colwise().mean();
  pooled.x = 0.3f * pooled.x;
  pooled.x = pooled.x.rowwise() + p.training.x.colwise().mean();
  const double before = measure_fidelity(p, pooled, false).spread_ratio;
  anchor.apply(pooled, false);
  CHECK(measure_fidelity(p, pooled, false).spread_ratio > 2.5 * before);
  // rows of a task without a fit, and groups of one window, are left as they are
  WindowSet other = shrunk(p.training, 0.3f);
  for (int& k : other.task) k = 6;
  const WindowSet other_before = other;
  anchor.apply(other, true);
  CHECK((other.x.array() == other_before.x.array()).all());
  WindowSet one = select_task_windows(shrunk(p.training, 0.3f), kPushWall, 1);
  const WindowSet one_before = one;
  anchor.apply(one, true);
  CHECK((one.x.array() == one_before.x.array()).all());
  // a checkpoint's values are checked
  nn::Matrix<float> bad = anchor.within();
  bad(kPushWall, 3) = -1;
  CHECK_THROWS_WITH(anchor.set(bad, anchor.pooled(), anchor.frames(), "ckpt"),
                    doctest::Contains("task 1, channel 3"));
  nn::Matrix<float> unseen = anchor.within();
  unseen(6, 0) = 0.1f;
  CHECK_THROWS(anchor.set(unseen, anchor.pooled(), anchor.frames(), "ckpt"));
}

TEST_CASE("window generator: an anchoring generator rescales its samples and round-trips its anchor") {
  const GeneratorTraining gt = tiny_training(true);
  WindowGenerator g = trained_tiny(gt);
  CHECK(g.spread_anchor().fitted(kPushWall));
  CHECK(g.spread_anchor().fitted(6));
  const diffusion::SampleOptions so = ddim4();
  const std::vector<int> tasks(8, kPushWall);
  const std::vector<double> starts(8, 0.0);
  const WindowSet a = g.sample(tasks, starts, so);
  // the same net and noise without the anchor: the anchor's own arithmetic on that set
  WindowGenerator f = trained_tiny(tiny_training(false));
  WindowSet b = f.sample(tasks, starts, so);
  CHECK_FALSE((a.x.array() == b.x.array()).all());
  g.spread_anchor().apply(b, true);
  CHECK((a.x.array() == b.x.array()).all());
  const ModelState st = g.save_state("generator");
  WindowGenerator h = make_unet_generator("tiny", 16, true, gt, 99);
  h.load_state(st, "test");
  CHECK((h.sample(tasks, starts, so).x.array() == a.x.array()).all());
  CHECK_THROWS_WITH(f.load_state(st, "ckpt"), doctest::Contains("buffers"));
}
