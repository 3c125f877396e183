// CRIL (tdgr-reference.md §5): replay by autoregressive rollouts. A diffusion start-state generator (an
// MLP denoiser over single states, conditioned on the task one-hot; with --generator gan the WGAN-GP) and a
// dynamics model (an MLP from state, one-hot and action to the absolute next state, trained with MSE) imagine
// trajectories of earlier tasks; the previous learner acts in them and labels every state with its action.
//
// Per replayed task (the tasks the start-state generator has seen), as many rollouts as fill the task's
// equal share of the n = ceil(r |D| / (1 - r)) generated states, each as long as the task's longest real
// trajectory. Where the reference differs, on purpose:
//  - it rolls out exactly 200 steps with no termination; here the task's real maximum length, as t-DGR's
//    replay, so the two methods replay the same trajectory lengths;
//  - its batch budget ceil(n / 6400) has no minimum of one per task, so tasks go unreplayed; here every
//    seen task gets its share;
//  - the learner's action is clipped to [-1, 1] before it enters the dynamics model, as the simulator
//    clips it, so the model is never queried outside the range it was trained on.
// Generated start states join the start-state generator's data, generated transitions the dynamics
// model's; the learner, the dynamics model and the start-state generator then train at the same time.
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "trainer/diffusion/mlp_denoiser.hpp"
#include "trainer/gan/wgan_gp.hpp"
#include "trainer/methods/gan_replay.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/window_generator.hpp"

namespace tdgr {

namespace {

constexpr int kDynamicsInput = kInputDim + kActionDim;  // state, one-hot, action

WindowGenerator make_start_generator(const RunConfig& cfg) {
  diffusion::MlpDenoiserConfig m;  // the reference's TimeMLP: 39 + 10 + 32 -> 128 ... 128 -> 39
  auto net = std::make_unique<diffusion::MlpDenoiser<float>>(m);
  Rng rng(derive_seed(cfg.seed, "cril/start/init"));
  net->init(rng);
  GeneratorTraining g = replay_generator_training(cfg);
  // The anchor's spreads are of whole trajectories; this generator makes first states only.
  g.anchor_spread = false;
  return WindowGenerator(std::move(net), g);
}

LearnerConfig dynamics_config(const RunConfig& cfg) {
  LearnerConfig c;
  c.input_dim = kDynamicsInput;
  c.hidden = cfg.learner.hidden;  // the reference: 4 x 512, as the learner
  c.output_dim = kObsDim;
  c.lr = cfg.learner.lr;
  c.threads = 1;
  return c;
}

// Real transitions of the chosen trajectories: (state, one-hot, action) -> next state; the last step's
// next state is the trajectory's final observation.
SampleSet real_transitions(const Dataset& ds, const std::vector<int>& trajectories) {
  const SampleSet pairs = make_samples(ds, trajectories);
  SampleSet t;
  t.inputs.resize(pairs.size(), kDynamicsInput);
  t.targets.resize(pairs.size(), kObsDim);
  t.inputs.leftCols(kInputDim) = pairs.inputs;
  t.inputs.rightCols(kActionDim) = pairs.targets;
  Eigen::Index row = 0;
  for (int i : trajectories) {
    const Trajectory& tr = ds.trajectories[i];
    for (int k = 0; k < tr.length; ++k, ++row) {
      const float* next = k + 1 < tr.length ? &tr.observations[static_cast<size_t>(k + 1) * kObsDim]
                                            : tr.final_observation.data();
      for (int c = 0; c < kObsDim; ++c) t.targets(row, c) = next[c];
    }
  }
  return t;
}

// The first state of every chosen trajectory, as one-state windows.
WindowSet real_start_states(const Dataset& ds, const std::vector<int>& trajectories) {
  WindowSet all = make_windows(ds, trajectories, 1);
  WindowSet s;
  s.horizon = 1;
  for (Eigen::Index i = 0; i < all.size(); ++i)
    if (all.start[i] == 0) {
      s.resize(s.size() + 1);
      s.x.row(s.size() - 1) = all.x.row(i);
      s.cond.row(s.size() - 1) = all.cond.row(i);
      s.start.back() = 0;
      s.task.back() = all.task[i];
    }
  return s;
}

// The start-state generator: the reference's diffusion model over single states or, with --generator
// gan, the WGAN-GP of the paper's GAN rows (trainer/gan/wgan_gp.hpp; start states are at t = 0, so
// without time conditioning).
class StartStates {
 public:
  explicit StartStates(const RunConfig& cfg) {
    if (cfg.replay.generator == GeneratorFamily::Gan)
      gan_ =
          std::make_unique<gan::StateGan>(gan_config(cfg, false), derive_seed(cfg.seed, "cril/start/init"));
    else
      diffusion_ = std::make_unique<WindowGenerator>(make_start_generator(cfg));
  }
  std::vector<int> seen_tasks() const { return gan_ ? gan_->seen_tasks() : diffusion_->seen_tasks(); }
  int max_length(int task) const { return gan_ ? gan_->max_length(task) : diffusion_->max_length(task); }
  void record_real(const Dataset& ds, const std::vector<int>& trajectories) {
    if (gan_)
      gan_->record_real(ds, trajectories);
    else
      diffusion_->record_real(ds, trajectories);
  }
  void train(const WindowSet& starts, long steps, std::uint64_t seed,
             const std::function<void(long, long, double)>& on_progress) {
    if (gan_)
      gan_->train(starts, steps, seed, on_progress);
    else
      diffusion_->train(starts, steps, seed, on_progress);
  }
  WindowSet sample(const std::vector<int>& tasks, const RunConfig& cfg, int stage) {
    if (gan_) return gan_->sample(tasks, {}, stage_seed(cfg, stage, "replay/gan"));
    return diffusion_->sample(tasks, {}, replay_sample_options(cfg, stage));
  }
  // The diffusion model's loss (figure 4); a GAN has none to speak of.
  bool has_loss() const { return diffusion_ != nullptr; }
  double average_loss(const WindowSet& w, std::uint64_t seed) { return diffusion_->average_loss(w, seed, 2); }

  std::vector<ModelState> save_state() {
    if (gan_) return gan_->save_state("cril/start_gan");
    return {diffusion_->save_state("cril/start_generator")};
  }
  void load_state(const std::vector<ModelState>& models, const std::string& source) {
    if (gan_) return gan_->load_state(models, "cril/start_gan", source);
    for (const ModelState& m : models)
      if (m.name == "cril/start_generator") return diffusion_->load_state(m, source);
    throw std::runtime_error(source + ": models: expected 'cril/start_generator'");
  }

 private:
  std::unique_ptr<WindowGenerator> diffusion_;
  std::unique_ptr<gan::StateGan> gan_;
};

class Cril final : public ReplayMethod {
 public:
  explicit Cril(const RunConfig& cfg)
      : start_(cfg), dynamics_(dynamics_config(cfg), derive_seed(cfg.seed, "cril/dynamics")) {}

  void learn_stage(StageContext& ctx) override {
    const RunConfig& cfg = ctx.config;
    const Stage& stage = ctx.stages[ctx.stage];
    StageReporter report(ctx);
    SampleSet samples = make_samples(ctx.data, stage.trajectories);
    SampleSet transitions = real_transitions(ctx.data, stage.trajectories);
    WindowSet starts = real_start_states(ctx.data, stage.trajectories);
    const std::vector<int> replayed = start_.seen_tasks();
    if (!replayed.empty()) {
      ctx.replay_s = timed([&] {
        const long long real = samples.size();
        SampleSet gen_pairs, gen_transitions;
        WindowSet gen_starts;
        rollout(ctx, replayed, real, gen_pairs, gen_transitions, gen_starts);
        json::Value f = replay_record(replayed, real, static_cast<long long>(gen_pairs.size()));
        f.set("rollouts", static_cast<long long>(gen_starts.size()));
        report.phase("replay", f,
                     "replay: " + std::to_string(gen_starts.size()) + " rollouts, " +
                         std::to_string(gen_pairs.size()) + " states");
        append_samples(samples, gen_pairs);
        append_samples(transitions, gen_transitions);
        append_windows(starts, gen_starts);
      });
    }
    start_.record_real(ctx.data, stage.trajectories);
    const long steps = stage_generator_steps(cfg, ctx.stage);
    double dynamics_s = 0, start_s = 0;
    run_concurrently({
        learner_job(ctx, samples, report),
        [&] {
          dynamics_s = timed([&] {
            train_epochs(
                dynamics_, transitions, cfg.learner.epochs_per_stage, cfg.learner.batch_size,
                stage_seed(cfg, ctx.stage, "cril/dynamics"),
                [&](const EpochReport& r) { report.epoch("dynamics", r); }, cfg.learner.lr_schedule);
          });
        },
        [&] {
          start_s = timed([&] {
            start_.train(
                starts, steps, stage_seed(cfg, ctx.stage, "cril/start"),
                [&](long done, long total, double loss) { report.steps("start-states", done, total, loss); });
          });
        },
    });
    ctx.generator_s = std::max(dynamics_s, start_s);
  }

  // Figure 4 for CRIL: the start-state generator's loss on each seen task's real start states.
  std::vector<double> generator_losses(const Dataset& data) override {
    if (probe_.size() == 0) {
      probe_ = real_start_states(data, every_trajectory(data));
    }
    std::vector<double> loss(kNumTasks, std::numeric_limits<double>::quiet_NaN());
    if (!start_.has_loss()) return {};
    for (int k : start_.seen_tasks()) {
      const WindowSet w = select_task_windows(probe_, k, kProbeWindows);
      if (w.size() > 0) loss[k] = start_.average_loss(w, derive_seed(kProbeSeed, k));
    }
    return loss;
  }

  std::vector<ModelState> save_state() override {
    std::vector<ModelState> s = start_.save_state();
    s.push_back(capture_model("cril/dynamics", dynamics_.params(), &dynamics_.optimizer()));
    return s;
  }
  void load_state(const std::vector<ModelState>& models, const std::string& source) override {
    start_.load_state(models, source);
    for (const ModelState& m : models)
      if (m.name == "cril/dynamics")
        return restore_model(m, dynamics_.params(), &dynamics_.optimizer(), source);
    throw std::runtime_error(source + ": models: expected 'cril/dynamics'");
  }

 private:
  void rollout(StageContext& ctx, const std::vector<int>& replayed, long long real, SampleSet& pairs,
               SampleSet& transitions, WindowSet& gen_starts) {
    const RunConfig& cfg = ctx.config;
    const long long share =
        replay_samples_per_task(cfg.replay.ratio, real, static_cast<int>(replayed.size()));
    std::vector<int> tasks;
    for (int k : replayed) {
      const int L = start_.max_length(k);
      for (long long m = 0; m < (share + L - 1) / L; ++m) tasks.push_back(k);
    }
    gen_starts = start_.sample(tasks, cfg, ctx.stage);
    Eigen::Index total = 0;
    for (int k : tasks) total += start_.max_length(k);
    pairs.inputs.resize(total, kInputDim);
    pairs.targets.resize(total, kActionDim);
    transitions.inputs.resize(total, kDynamicsInput);
    transitions.targets.resize(total, kObsDim);
    // Roll each task's batch of rollouts forward together: one learner and one dynamics call per step.
    Eigen::Index row = 0;
    nn::Matrix<float> state, action, dyn_in, next;
    for (int k : replayed) {
      std::vector<Eigen::Index> members;
      for (size_t i = 0; i < tasks.size(); ++i)
        if (tasks[i] == k) members.push_back(static_cast<Eigen::Index>(i));
      const Eigen::Index m = static_cast<Eigen::Index>(members.size());
      state.setZero(m, kInputDim);
      for (Eigen::Index i = 0; i < m; ++i) {
        state.row(i).head(kObsDim) = gen_starts.x.row(members[i]);
        state(i, kObsDim + k) = 1.0f;
      }
      dyn_in.resize(m, kDynamicsInput);
      for (int t = 0; t < start_.max_length(k); ++t) {
        ctx.learner.predict(state, action);
        dyn_in.leftCols(kInputDim) = state;
        dyn_in.rightCols(kActionDim) = action.cwiseMax(-1.0f).cwiseMin(1.0f);
        dynamics_.predict(dyn_in, next);
        for (Eigen::Index i = 0; i < m; ++i) {
          // Rows are laid out rollout by rollout: rollout i's step t.
          const Eigen::Index r = row + i * start_.max_length(k) + t;
          pairs.inputs.row(r) = state.row(i);
          pairs.targets.row(r) = action.row(i);
          transitions.inputs.row(r) = dyn_in.row(i);
          transitions.targets.row(r) = next.row(i);
        }
        state.leftCols(kObsDim) = next;
      }
      row += m * start_.max_length(k);
    }
  }

  StartStates start_;
  Learner dynamics_;
  WindowSet probe_;
};

std::unique_ptr<Method> make_cril(const RunConfig& cfg) { return std::make_unique<Cril>(cfg); }

}  // namespace

// Its generator makes start states, not windows: no replay fidelity, no generator.tdgrg, no oracle.
TDGR_DEFINE_METHOD(cril){"cril", "CRIL", "diffusion", false, false, false, &make_cril};

}  // namespace tdgr
