#include "trainer/methods/replay_common.hpp"
#include "trainer/parallel.hpp"

#include <chrono>
#include <cstdio>

namespace tdgr {

diffusion::SampleOptions replay_sample_options(const RunConfig& cfg, int stage) {
  diffusion::SampleOptions o;
  o.sampler = cfg.replay.sampler;
  o.ddim_steps = cfg.replay.ddim_steps;
  o.threads = cfg.threads;
  o.seed = stage_seed(cfg, stage, "replay/sample");
  return o;
}

GeneratorTraining replay_generator_training(const RunConfig& cfg) {
  GeneratorTraining g;
  g.diffusion.timesteps = cfg.replay.diffusion_steps;
  g.diffusion.prediction = cfg.replay.prediction;
  // Standardised windows have unit spread per channel: clamping x0 to [-1, 1] would cut a third of
  // them; +-5 sd keeps what the data holds and still stops a runaway sample.
  g.standardize = cfg.replay.window_norm == WindowNorm::Task;
  if (g.standardize) g.diffusion.clip_range = kStandardizedClipRange;
  g.anchor_spread = cfg.replay.spread == ReplaySpread::Anchor;
  g.lr = cfg.replay.gen_lr;
  g.batch_size = cfg.replay.gen_batch_size;
  g.shards = cfg.replay.gen_shards;
  return g;
}

json::Value replay_record(const std::vector<int>& replayed, long long real_pairs,
                          long long generated_states) {
  json::Value f;
  f.set("tasks", replayed);
  f.set("real_pairs", real_pairs);
  f.set("generated_states", generated_states);
  return f;
}

void label_replayed(Learner& learner, SampleSet& s, Eigen::Index first) {
  learner.predict_rows(s.inputs, first, s.size() - first, s.targets);
}

void run_concurrently(const std::vector<std::function<void()>>& jobs) {
  if (jobs.empty()) return;
  run_workers(static_cast<int>(jobs.size()), [&](int w) { jobs[static_cast<size_t>(w)](); });
}

void StageReporter::epoch(const char* phase, const EpochReport& r) {
  std::lock_guard<std::mutex> lock(mu_);
  if (ctx_.on_epoch) ctx_.on_epoch(phase, r);
}

void StageReporter::steps(const char* what, long done, long total, double loss) {
  json::Value f;
  f.set("step", static_cast<long long>(done));
  f.set("steps", static_cast<long long>(total));
  f.set("loss", loss);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s step %ld/%ld loss %.5f", what, done, total, loss);
  phase(what, f, buf);
}

void StageReporter::phase(const char* phase, const json::Value& fields, const std::string& status) {
  std::lock_guard<std::mutex> lock(mu_);
  if (ctx_.on_phase) ctx_.on_phase(phase, fields, status);
}

long stage_generator_steps(const RunConfig& cfg, int stage) {
  return cfg.replay.gen_steps + (stage == 0 ? cfg.replay.gen_warmup_steps : 0);
}

int stage_learner_epochs(const RunConfig& cfg, int stage) {
  return stage == 0 && cfg.learner.first_stage_epochs > 0 ? cfg.learner.first_stage_epochs
                                                          : cfg.learner.epochs_per_stage;
}

std::function<void()> learner_job(StageContext& ctx, const SampleSet& samples, StageReporter& report) {
  return [&ctx, &samples, &report] {
    const RunConfig& cfg = ctx.config;
    ctx.learner_s = timed([&] {
      train_epochs(
          ctx.learner, samples, stage_learner_epochs(cfg, ctx.stage), cfg.learner.batch_size,
          stage_seed(cfg, ctx.stage, "learner"), [&](const EpochReport& r) { report.epoch("learner", r); },
          cfg.learner.lr_schedule);
    });
  };
}

std::vector<int> every_trajectory(const Dataset& data) {
  std::vector<int> all(data.trajectories.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

double timed(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace tdgr
