#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "runtime/task_registry.hpp"
#include "trainer/cli/commands.hpp"

namespace tdgr {

RunConfig resolve_run_config(const TrainArgs& a) {
  RunConfig c = preset_config(a.preset);
  const RunConfig& g = a.given;
  for (const std::string& f : a.overrides) {
    if (f == "--benchmark")
      c.benchmark = g.benchmark;
    else if (f == "--method")
      c.method = g.method;
    else if (f == "--seed")
      c.seed = g.seed;
    else if (f == "--threads")
      c.threads = g.threads;
    else if (f == "--data")
      c.data_path = g.data_path;
    else if (f == "--demos-per-task")
      c.demos_per_task = g.demos_per_task;
    else if (f == "--epochs")
      c.epochs_per_stage = g.epochs_per_stage;
    else if (f == "--multitask-epochs")
      c.multitask_epochs = g.multitask_epochs;
    else if (f == "--first-stage-epochs")
      c.first_stage_epochs = g.first_stage_epochs;
    else if (f == "--batch-size")
      c.batch_size = g.batch_size;
    else if (f == "--lr")
      c.lr = g.lr;
    else if (f == "--lr-schedule")
      c.lr_schedule = g.lr_schedule;
    else if (f == "--eval-episodes")
      c.eval_episodes = g.eval_episodes;
    else if (f == "--reference")
      c.reference_run = g.reference_run;
    else if (f == "--replay-ratio")
      c.replay_ratio = g.replay_ratio;
    else if (f == "--unet")
      c.unet = g.unet;
    else if (f == "--horizon")
      c.horizon = g.horizon;
    else if (f == "--gen-steps")
      c.gen_steps = g.gen_steps;
    else if (f == "--gen-warmup-steps")
      c.gen_warmup_steps = g.gen_warmup_steps;
    else if (f == "--gen-batch-size")
      c.gen_batch_size = g.gen_batch_size;
    else if (f == "--gen-lr")
      c.gen_lr = g.gen_lr;
    else if (f == "--diffusion-steps")
      c.diffusion_steps = g.diffusion_steps;
    else if (f == "--sampler")
      c.sampler = g.sampler;
    else if (f == "--ddim-steps")
      c.ddim_steps = g.ddim_steps;
    else if (f == "--prediction")
      c.prediction = g.prediction;
    else if (f == "--window-norm")
      c.window_norm = g.window_norm;
    else if (f == "--replay")
      c.replay_source = g.replay_source;
    else
      throw std::logic_error("unhandled flag " + f);
  }
  return c;
}

namespace {
std::string pct(const json::Value& v) {
  if (v.is_null() || !std::isfinite(v.as_double())) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100 * v.as_double());
  return buf;
}
}  // namespace

int run_train(const TrainArgs& args) {
  if (args.run.resume && !args.overrides.empty())
    std::fprintf(stderr,
                 "tdgr: note: --resume continues with the run's own config.json; %zu flag(s) ignored\n",
                 args.overrides.size());
  const RunConfig cfg = args.run.resume ? RunConfig{} : resolve_run_config(args);
  if (!args.run.resume) validate(cfg);
  const json::Value m = run_training(cfg, args.run);

  std::printf("%s %s (preset %s, seed %llu): %s\n", m.at("benchmark").as_string().c_str(),
              m.at("method").as_string().c_str(), m.at("preset").as_string().c_str(),
              static_cast<unsigned long long>(m.at("seed").as_uint64()),
              m.at("complete").as_bool() ? "complete" : "stopped early");
  std::printf("%-18s %8s %12s %11s %9s\n", "task", "final %", "after own %", "forgetting", "FT");
  const json::Value& per = m.at("per_task");
  for (int i = 0; i < kNumTasks; ++i) {
    const json::Value& t = per.at(task_entry(i).info.name);
    const auto& own = t.at("after_own_stage").as_array();
    std::printf("%-18s %8s %12s %11s %9s\n", task_entry(i).info.name, pct(t.at("final")).c_str(),
                own.empty() ? "-" : pct(own.back()).c_str(), pct(t.at("forgetting")).c_str(),
                pct(t.at("forward_transfer")).c_str());
  }
  const json::Value& timing = m.at("timing_s");
  std::printf("average success %s%% | forgetting %s | forward transfer %s (fixed 0.5 reference: %s)\n",
              pct(m.at("average_success")).c_str(), pct(m.at("forgetting")).c_str(),
              pct(m.at("forward_transfer")).c_str(), pct(m.at("forward_transfer_fixed_reference")).c_str());
  std::printf(
      "wall time %.0f s (replay %.0f s, learner %.0f s, generator %.0f s, eval %.0f s), peak RSS %.0f MiB; "
      "results in %s/metrics.json\n",
      timing.at("total").as_double(), timing.at("replay").as_double(), timing.at("learner").as_double(),
      timing.at("generator").as_double(), timing.at("eval").as_double(),
      m.at("peak_rss_bytes").as_double() / (1 << 20), args.run.out_dir.c_str());
  return 0;
}

}  // namespace tdgr
