// The two methods that need nothing but the learner: finetune (only the current stage's data; the
// lower bound) and multitask (all tasks' data at once; the upper bound), and the single-task
// reference runs that forward transfer needs (a fresh learner per task).
#include <stdexcept>

#include "tdgr/rng.hpp"
#include "tdgr/task.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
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
  train_epochs(
      ctx.learner, samples, epochs, ctx.config.learner.batch_size,
      stage_seed(ctx.config, ctx.stage, "learner"), [&](const EpochReport& r) { ctx.on_epoch("learner", r); },
      ctx.config.learner.lr_schedule);
}

class Finetune final : public Method {
 public:
  void learn_stage(StageContext& ctx) override { train_on_stage(ctx, learner_epochs(ctx.config, ctx.stage)); }
};

class Multitask final : public Method {
 public:
  std::vector<Stage> stream(const RunConfig&, const Dataset& data) const override {
    return make_multitask_stream(data);
  }
  int learner_epochs(const RunConfig& cfg, int) const override { return cfg.learner.multitask_epochs; }
  void learn_stage(StageContext& ctx) override { train_on_stage(ctx, learner_epochs(ctx.config, ctx.stage)); }
};

class SingleTask final : public Method {
 public:
  std::vector<Stage> stream(const RunConfig& cfg, const Dataset& data) const override {
    if (cfg.benchmark != Benchmark::CW10)
      throw std::runtime_error("--method single: runs on --benchmark cw10 only");
    return make_stream(Benchmark::CW10, data);
  }
  void learn_stage(StageContext& ctx) override {
    ctx.learner.reset(stage_seed(ctx.config, ctx.stage, "single/init"));
    train_on_stage(ctx, learner_epochs(ctx.config, ctx.stage));
  }
  std::vector<int> eval_tasks(const std::vector<Stage>& stages, int stage) const override {
    return {stages[stage].own_task};
  }
};

std::unique_ptr<Method> make_finetune(const RunConfig&) { return std::make_unique<Finetune>(); }
std::unique_ptr<Method> make_multitask(const RunConfig&) { return std::make_unique<Multitask>(); }
std::unique_ptr<Method> make_single(const RunConfig&) { return std::make_unique<SingleTask>(); }

}  // namespace

// name, label, generator, window replay, time-conditioned, single-task, factory
TDGR_DEFINE_METHOD(finetune){"finetune", "finetune", nullptr, false, false, false, &make_finetune};
TDGR_DEFINE_METHOD(multitask){"multitask", "multitask", nullptr, false, false, false, &make_multitask};
TDGR_DEFINE_METHOD(single){"single", "single", nullptr, false, false, true, &make_single};

std::unique_ptr<Method> make_method(const RunConfig& cfg) { return method_info(cfg.method).make(cfg); }

}  // namespace tdgr
