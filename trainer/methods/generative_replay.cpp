// t-DGR and DGR (tdgr-reference.md §4, §5; the paper's algorithm 1). Before every stage after the
// first, the previous generator (EMA weights) generates windows of every task it has seen, the previous
// learner labels each generated state with its action, and then the learner and the generator train on
// the real data plus the generated data at the same time: the learner on half of the run's --threads (at
// least one; learner_threads), the generator on the others, and on all of them once the learner is done
// (thread_team.hpp; the results are the same for every thread count).
//
//   budget   n = ceil(r |D| / (1 - r)) generated states for the stage's |D| real pairs, ceil(n / K) for
//            each of the K replayed tasks (the tasks the generator has seen: in CW20's second pass all
//            ten, the current one included, as the reference; in BB10 every task met so far).
//   tdgr     per replayed trajectory, one window at each of the starts 0, H, 2H, ... of the task's
//            longest real trajectory L (the last moved back to end at L - 1), so every timestep
//            0 .. L - 1 is generated exactly once per trajectory, conditioned on the timestep; as many
//            trajectories as fill the task's share. The reference instead queries every start
//            0 .. maxi - 15 with its over-long maxi values, so timesteps repeat up to 16 times.
//   dgr      ceil(share / H) windows per task drawn i.i.d. (the U-net has no trajectory-time input);
//            every frame is a learner sample.
//   oracle   (--replay oracle, a diagnostic) stored real trajectories of the same tasks through the
//            same budget and labelling (replay/oracle_replay.hpp); the generator is not trained.
//   buffer   (--replay buffer) the oracle's replay, drawn from a buffer that holds a copy of every past
//            stage's trajectories, as a method that stores real data must: the same results as the
//            oracle, with the memory a growing replay buffer takes (the bounded-memory contrast).
// Generated windows (with their starts) join the generator's training set for the stage, beside the
// real windows of the stage's own data (read from the dataset as batches are drawn, not copied); the
// labelled states are written straight after the stage's real pairs in the learner's training set.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>

#include "trainer/methods/gan_replay.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/replay/oracle_replay.hpp"
#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/replay_plan.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/thread_team.hpp"

namespace tdgr {

namespace {

class WindowReplay final : public ReplayMethod {
 public:
  WindowReplay(const RunConfig& cfg, bool time_conditioned)
      : gen_(make_unet_generator(cfg.replay.unet, cfg.replay.horizon, time_conditioned,
                                 replay_generator_training(cfg), derive_seed(cfg.seed, "generator"))),
        oracle_(cfg.replay.source != ReplaySource::Generator),
        buffered_(cfg.replay.source == ReplaySource::Buffer),
        fidelity_sampling_(replay_sample_options(cfg, 0)),
        team_(std::make_unique<ThreadTeam>(cfg.threads)) {
    gen_.set_team(team_.get());
    fidelity_sampling_.seed = kProbeSeed;  // the same noise after every stage, so the rows compare
  }

  void learn_stage(StageContext& ctx) override {
    const RunConfig& cfg = ctx.config;
    const Stage& stage = ctx.stages[ctx.stage];
    StageReporter report(ctx);
    // the stage's real windows, read from the dataset, then the generated ones (windows.hpp)
    WindowSource windows(ctx.data, stage.trajectories, gen_.horizon());
    WindowSet gen_windows;
    SampleSet samples;  // the stage's real pairs, then the labelled replay
    const std::vector<int> replayed = gen_.seen_tasks();
    if (replayed.empty()) {
      samples = make_samples(ctx.data, stage.trajectories);
    } else {
      const long long real = count_samples(ctx.data, stage.trajectories);
      ctx.replay_s = timed([&] {
        samples = replay(ctx, replayed, real, gen_windows);
        const long long generated = samples.size() - real;
        json::Value f = replay_record(replayed, real, generated);
        f.set("generated_windows", static_cast<long long>(gen_windows.size()));
        report.phase("replay", f,
                     "replay: " + std::to_string(generated) + " states of " +
                         std::to_string(replayed.size()) + " tasks");
        windows.append(gen_windows);
      });
    }
    gen_.record_real(ctx.data, stage.trajectories);
    const long steps = oracle_ ? 0 : stage_generator_steps(cfg, ctx.stage);
    // the learner's threads are busy until it is done
    team_->set_active(std::max(1, cfg.threads - learner_threads(cfg)));
    const std::function<void()> learn = learner_job(ctx, samples, report);
    run_concurrently({
        [&] {
          learn();
          team_->set_active(cfg.threads);
        },
        [&] {
          if (steps == 0) return;
          ctx.generator_s = timed([&] {
            gen_.train(
                windows, steps, stage_seed(cfg, ctx.stage, "generator/train"),
                [&](long done, long total, double loss) { report.steps("generator", done, total, loss); });
          });
        },
    });
  }

  std::vector<double> generator_losses(const Dataset& data) override {
    if (oracle_) return {};
    if (probe_.empty()) {
      // Task by task: every window of every trajectory at once is hundreds of MB at 100 demonstrations a
      // task, for a selection of kProbeWindows each (the same rows, in the same order, either way).
      const std::vector<int> task_of = trajectory_task_indices(data);
      for (int k = 0; k < kNumTasks; ++k) {
        std::vector<int> own;
        for (size_t t = 0; t < task_of.size(); ++t)
          if (task_of[t] == k) own.push_back(static_cast<int>(t));
        probe_.push_back(select_task_windows(make_windows(data, own, gen_.horizon()), k, kProbeWindows));
      }
    }
    std::vector<double> loss(kNumTasks, std::numeric_limits<double>::quiet_NaN());
    for (int k : gen_.seen_tasks())
      if (probe_[k].size() > 0) loss[k] = gen_.average_loss(probe_[k], derive_seed(kProbeSeed, k), 2);
    return loss;
  }

  bool measures_fidelity() const override { return !oracle_; }
  std::vector<TaskFidelity> replay_fidelity(const Dataset& data, const Dataset& held_out) override {
    if (oracle_) return {};
    std::vector<TaskFidelity> out;
    // Each task's probe is made again at every stage and dropped after it (the same windows each time):
    // kept, they would grow the run's resting memory by about a megabyte for every task it has seen.
    for (int k : gen_.seen_tasks())
      out.push_back(generator_fidelity(gen_, make_fidelity_probe(held_out, data, k, gen_.horizon()),
                                       fidelity_sampling_));
    return out;
  }

  std::vector<ModelState> save_state() override { return {gen_.save_state("generator")}; }
  void load_state(const std::vector<ModelState>& models, const std::string& source) override {
    for (const ModelState& m : models)
      if (m.name == "generator") return gen_.load_state(m, source);
    throw std::runtime_error(source + ": models: expected a 'generator' model for this method");
  }

 private:
  // The stage's `real` pairs followed by the replayed states, labelled by the previous learner, and the
  // generated windows (none from stored replay) into `out`. The set is allocated once, after the replay
  // is drawn, at its final size: no second copy of it is held while the two are joined.
  SampleSet replay(StageContext& ctx, const std::vector<int>& replayed, long long real, WindowSet& out) {
    const RunConfig& cfg = ctx.config;
    const std::vector<int>& own = ctx.stages[ctx.stage].trajectories;
    const long long share =
        replay_samples_per_task(cfg.replay.ratio, real, static_cast<int>(replayed.size()));
    SampleSet s;
    if (oracle_) {
      const std::uint64_t seed = stage_seed(cfg, ctx.stage, "replay/oracle");
      if (buffered_) fill_buffer(ctx);
      const nn::Matrix<float> inputs =
          buffered_ ? oracle_replay_inputs(buffer_, buffer_stages_, ctx.stage, replayed, share, seed)
                    : oracle_replay_inputs(ctx.data, ctx.stages, ctx.stage, replayed, share, seed);
      s = make_samples(ctx.data, own, inputs.rows());
      s.inputs.bottomRows(inputs.rows()) = inputs;
    } else {
      const ReplayPlan plan = plan_replay(gen_, replayed, share);
      out = gen_.sample(plan.tasks, plan.starts, replay_sample_options(cfg, ctx.stage));
      s = make_samples(ctx.data, own, plan.states());
      write_planned_inputs(out, plan, s.inputs, real);
    }
    label_replayed(ctx.learner, s, real);
    return s;
  }

  // Copies every stage before ctx.stage into the buffer (after a resume, all of them at once), keeping the
  // stages' order, so that the oracle's draw from it is the oracle's draw from the dataset.
  void fill_buffer(const StageContext& ctx) {
    buffer_.tasks = ctx.data.tasks;
    while (static_cast<int>(buffer_stages_.size()) < ctx.stage) {
      const Stage& from = ctx.stages[buffer_stages_.size()];
      Stage copy = from;
      copy.trajectories.clear();
      for (int t : from.trajectories) {
        copy.trajectories.push_back(static_cast<int>(buffer_.trajectories.size()));
        buffer_.trajectories.push_back(ctx.data.trajectories[static_cast<size_t>(t)]);
      }
      buffer_stages_.push_back(std::move(copy));
    }
  }

  WindowGenerator gen_;
  bool oracle_;  // stored replay, from the dataset or the buffer; the generator is not trained
  bool buffered_;
  Dataset buffer_;
  std::vector<Stage> buffer_stages_;
  std::vector<WindowSet> probe_;
  diffusion::SampleOptions fidelity_sampling_;
  std::unique_ptr<ThreadTeam> team_;  // the generator's training threads
};

// --generator gan: the same methods over single states (gan_replay.cpp).
std::unique_ptr<Method> make_tdgr(const RunConfig& cfg) {
  if (cfg.replay.generator == GeneratorFamily::Gan) return make_gan_replay(cfg, true);
  return std::make_unique<WindowReplay>(cfg, true);
}
std::unique_ptr<Method> make_dgr(const RunConfig& cfg) {
  if (cfg.replay.generator == GeneratorFamily::Gan) return make_gan_replay(cfg, false);
  return std::make_unique<WindowReplay>(cfg, false);
}

}  // namespace

// name, label, generator, window replay, time-conditioned, single-task, factory
TDGR_DEFINE_METHOD(tdgr){"tdgr", "t-DGR", "diffusion", true, true, false, &make_tdgr};
TDGR_DEFINE_METHOD(dgr){"dgr", "DGR", "diffusion", true, false, false, &make_dgr};

}  // namespace tdgr
