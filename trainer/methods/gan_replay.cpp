// t-DGR and DGR with the WGAN-GP generator of the paper's GAN rows (--generator gan;
// trainer/gan/wgan_gp.hpp): the same protocol as generative_replay.cpp over single states instead of windows.
// Before every stage after the first, the previous generator makes each seen task's share of the n = ceil(r
// |D| / (1 - r)) generated states (t-DGR: whole trajectories of the task's longest real length L, every
// timestep 0 .. L - 1 once, conditioned on it, as the reference's "single states at times 0 .. maxi - 1";
// DGR: i.i.d. states), the previous learner labels them, and the learner and the GAN then train at the same
// time, the GAN for --gen-steps critic steps (plus --gen-warmup-steps at the first stage) on the stage's
// real states and the generated ones.
#include <memory>

#include "trainer/gan/wgan_gp.hpp"
#include "trainer/methods/gan_replay.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/replay/replay_budget.hpp"
#include "trainer/replay/replay_plan.hpp"

namespace tdgr {

gan::GanConfig gan_config(const RunConfig& cfg, bool time_conditioned) {
  gan::GanConfig g;
  g.time_conditioned = time_conditioned;
  g.batch_size = cfg.replay.gen_batch_size;
  g.generator_hidden = cfg.replay.gan_hidden;
  return g;
}

namespace {

class GanReplay final : public ReplayMethod {
 public:
  GanReplay(const RunConfig& cfg, bool time_conditioned)
      : gan_(gan_config(cfg, time_conditioned), derive_seed(cfg.seed, "generator")) {}

  void learn_stage(StageContext& ctx) override {
    const RunConfig& cfg = ctx.config;
    const Stage& stage = ctx.stages[ctx.stage];
    StageReporter report(ctx);
    SampleSet samples;  // the stage's real pairs, then the labelled replay
    WindowSet states = make_windows(ctx.data, stage.trajectories, 1);
    const std::vector<int> replayed = gan_.seen_tasks();
    if (replayed.empty()) {
      samples = make_samples(ctx.data, stage.trajectories);
    } else {
      const long long real = count_samples(ctx.data, stage.trajectories);
      ctx.replay_s = timed([&] {
        const long long share =
            replay_samples_per_task(cfg.replay.ratio, real, static_cast<int>(replayed.size()));
        const ReplayPlan plan = plan_replay(
            1, gan_.time_conditioned(), [this](int k) { return gan_.max_length(k); }, replayed, share);
        const WindowSet generated =
            gan_.sample(plan.tasks, plan.starts, stage_seed(cfg, ctx.stage, "replay/gan"));
        samples = make_samples(ctx.data, stage.trajectories, plan.states());
        write_planned_inputs(generated, plan, samples.inputs, real);
        label_replayed(ctx.learner, samples, real);
        report.phase("replay", replay_record(replayed, real, plan.states()),
                     "replay: " + std::to_string(plan.states()) + " GAN states of " +
                         std::to_string(replayed.size()) + " tasks");
        append_windows(states, generated);
      });
    }
    gan_.record_real(ctx.data, stage.trajectories);
    const long steps = stage_generator_steps(cfg, ctx.stage);
    run_concurrently({
        learner_job(ctx, samples, report),
        [&] {
          ctx.generator_s = timed([&] {
            gan_.train(
                states, steps, stage_seed(cfg, ctx.stage, "generator/train"),
                [&](long done, long total, double loss) { report.steps("generator", done, total, loss); });
          });
        },
    });
  }

  std::vector<ModelState> save_state() override { return gan_.save_state("gan"); }
  void load_state(const std::vector<ModelState>& models, const std::string& source) override {
    gan_.load_state(models, "gan", source);
  }

 private:
  gan::StateGan gan_;
};

}  // namespace

std::unique_ptr<Method> make_gan_replay(const RunConfig& cfg, bool time_conditioned) {
  return std::make_unique<GanReplay>(cfg, time_conditioned);
}

}  // namespace tdgr
