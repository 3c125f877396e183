// PackNet, the paper's parameter-isolation baseline: finetune whose every stage trains only the weights
// no earlier stage keeps, prunes them, and retrains what it keeps (trainer/regularizers/packnet_masks.hpp).
// Each task is evaluated, and exported, with the weights of the stages up to the one that learnt it.
// On BB10 the stages are the stream's buckets (the paper's "at regular training intervals"), and every
// task acts with all the weights learnt so far, as the paper's "last fixed set of parameters"; on CW20
// every stage is its own, so the second pass has the 25 % of weights the first left free, and less.
// --packnet-eval whole is the reference's evaluation (its eval(9) masks nothing on CW10): every task acts
// with all the weights learnt so far, later stages' included.
#include "tdgr/task.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/regularizers/packnet_masks.hpp"
#include "trainer/train_loop.hpp"

namespace tdgr {

namespace {

class PackNet final : public Method {
 public:
  int learner_epochs(const RunConfig& cfg, int) const override {
    return cfg.learner.epochs_per_stage + packnet_retrain_epochs(cfg);
  }

  void learn_stage(StageContext& ctx) override {
    const RunConfig& cfg = ctx.config;
    const int s = ctx.stage;
    const SampleSet samples = make_samples(ctx.data, ctx.stages[s].trajectories);
    const LrSchedule schedule = cfg.learner.lr_schedule;
    const int retrain = packnet_retrain_epochs(cfg);
    const AfterStep keep_frozen = [this](Learner& learner) { masks_.keep_frozen(learner); };
    // Epochs are reported as one count over both phases.
    auto report = [&](int offset) {
      return [&ctx, offset, total = learner_epochs(cfg, s)](const EpochReport& r) {
        EpochReport all = r;
        all.epoch = offset + r.epoch;
        all.epochs = total;
        ctx.on_epoch("learner", all);
      };
    };

    masks_.begin(ctx.learner, s, PackNetMasks::Phase::train);
    train_epochs(ctx.learner, samples, cfg.learner.epochs_per_stage, cfg.learner.batch_size,
                 stage_seed(cfg, s, "learner"), report(0), schedule, {}, keep_frozen);
    masks_.prune(ctx.learner, s, s == 0 ? cfg.packnet.first_prune : cfg.packnet.prune);
    masks_.begin(ctx.learner, s, PackNetMasks::Phase::retrain);
    if (retrain > 0)
      train_epochs(ctx.learner, samples, retrain, cfg.learner.batch_size,
                   stage_seed(cfg, s, "learner/retrain"), report(cfg.learner.epochs_per_stage), schedule, {},
                   keep_frozen);
    // --packnet-eval whole: every task acts with everything learnt so far, as a stage of no task of its own
    masks_.finish_stage(s, cfg.packnet.eval == PacknetEval::Whole ? -1 : ctx.stages[s].own_task, kNumTasks);
  }

  PolicyMasks policy_masks() const override { return masks_.policy_masks(); }
  std::vector<ModelState> save_state() override { return masks_.save_state(); }
  void load_state(const std::vector<ModelState>& models, const std::string& source) override {
    masks_.load_state(models, source);
  }

 private:
  PackNetMasks masks_;
};

std::unique_ptr<Method> make_packnet(const RunConfig&) { return std::make_unique<PackNet>(); }

}  // namespace

TDGR_DEFINE_METHOD(packnet){"packnet", "PackNet",     nullptr,   false, false,
                            false,     &make_packnet, "packnet", true};

}  // namespace tdgr
