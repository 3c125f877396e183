// The two methods that need nothing but the learner: finetune (only the current stage's data; the
// lower bound) and multitask (all tasks' data at once; the upper bound), and the single-task
// reference runs that forward transfer needs (a fresh learner per task).
#include <stdexcept>

#include "runtime/rng.hpp"
#include "runtime/task.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/samples.hpp"

namespace tdgr {

std::vector<Stage> Method::stream(const RunConfig& cfg, const Dataset& data) const {
  return make_stream(cfg.benchmark, data);
}

std::vector<int> Method::eval_tasks(const std::vector<Stage>&, int) const {
  std::vector<int> all;
  for (int i = 0; i < kNumTasks; ++i) all.push_back(i);
  return all;
}

std::uint64_t stage_seed(const RunConfig& cfg, int stage, const char* what) {
  return derive_seed(derive_seed(cfg.seed, what), static_cast<std::uint64_t>(stage));
}

namespace {

void train_on_stage(StageContext& ctx, int epochs) {
  const SampleSet samples = make_samples(ctx.data, ctx.stages[ctx.stage].trajectories);
  train_epochs(ctx.learner, samples, epochs, ctx.config.batch_size,
               stage_seed(ctx.config, ctx.stage, "learner"),
               [&](const EpochReport& r) { ctx.on_epoch("learner", r); },
               lr_schedule_from_name(ctx.config.lr_schedule));
}

class Finetune final : public Method {
 public:
  void learn_stage(StageContext& ctx) override { train_on_stage(ctx, ctx.config.epochs_per_stage); }
};

class Multitask final : public Method {
 public:
  std::vector<Stage> stream(const RunConfig&, const Dataset& data) const override {
    return make_multitask_stream(data);
  }
  void learn_stage(StageContext& ctx) override { train_on_stage(ctx, ctx.config.multitask_epochs); }
};

class SingleTask final : public Method {
 public:
  std::vector<Stage> stream(const RunConfig& cfg, const Dataset& data) const override {
    if (cfg.benchmark != "cw10") throw std::runtime_error("--method single: runs on --benchmark cw10 only");
    return make_stream("cw10", data);
  }
  void learn_stage(StageContext& ctx) override {
    ctx.learner.reset(stage_seed(ctx.config, ctx.stage, "single/init"));
    train_on_stage(ctx, ctx.config.epochs_per_stage);
  }
  std::vector<int> eval_tasks(const std::vector<Stage>& stages, int stage) const override {
    return {stages[stage].own_task};
  }
  bool single_task() const override { return true; }
};

}  // namespace

std::unique_ptr<Method> make_method(const RunConfig& cfg) {
  const std::string& name = cfg.method;
  if (name == "finetune") return std::make_unique<Finetune>();
  if (name == "multitask") return std::make_unique<Multitask>();
  if (name == "single") return std::make_unique<SingleTask>();
  if (name == "tdgr") return make_window_replay(cfg, true);
  if (name == "dgr") return make_window_replay(cfg, false);
  if (name == "cril") return make_cril(cfg);
  throw std::runtime_error("--method: unknown method '" + name +
                           "'; valid: finetune, multitask, single, tdgr, dgr, cril");
}

}  // namespace tdgr
