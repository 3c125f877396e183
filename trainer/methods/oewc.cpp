// oEWC (online elastic weight consolidation), the paper's regularisation baseline: finetune whose loss
// from the second stage on carries the anchor of trainer/regularizers/ewc_penalty.hpp, consolidated
// after every stage. On BB10 the stages are the stream's fixed-size buckets, so consolidating after each
// is the paper's "at regular training intervals" (no task boundaries there); on CW20 every stage is one.
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/regularizers/ewc_penalty.hpp"
#include "trainer/train_loop.hpp"

namespace tdgr {

namespace {

class Oewc final : public Method {
 public:
  void learn_stage(StageContext& ctx) override {
    const RunConfig& cfg = ctx.config;
    const SampleSet samples = make_samples(ctx.data, ctx.stages[ctx.stage].trajectories);
    LossTerm anchor;
    if (penalty_.active())
      anchor = [this, &cfg](Learner& learner) { return penalty_.add_gradient(learner, cfg.ewc.lambda); };
    train_epochs(
        ctx.learner, samples, learner_epochs(cfg, ctx.stage), cfg.learner.batch_size,
        stage_seed(cfg, ctx.stage, "learner"), [&](const EpochReport& r) { ctx.on_epoch("learner", r); },
        cfg.learner.lr_schedule, anchor);
    penalty_.consolidate(ctx.learner, samples, cfg.learner.batch_size, cfg.ewc.gamma);
  }

  std::vector<ModelState> save_state() override { return penalty_.save_state(); }
  void load_state(const std::vector<ModelState>& models, const std::string& source) override {
    penalty_.load_state(models, source);
  }

 private:
  EwcPenalty penalty_;
};

std::unique_ptr<Method> make_oewc(const RunConfig&) { return std::make_unique<Oewc>(); }

}  // namespace

TDGR_DEFINE_METHOD(oewc){"oewc", "oEWC", nullptr, false, false, false, &make_oewc, "ewc"};

}  // namespace tdgr
