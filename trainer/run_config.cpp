#include "trainer/run_config.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trainer/choices.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/replay/window_generator.hpp"

namespace tdgr {

namespace {
struct PresetRow {
  const char* name;
  int demos_per_task, epochs_per_stage, multitask_epochs, eval_episodes;
  LrSchedule lr_schedule;
  const char* unet;
  long gen_steps, gen_warmup_steps;
  int gen_batch_size;
  double gen_lr;
  Sampler sampler;
  int ddim_steps;
  Prediction prediction;
  WindowNorm window_norm;
  ReplaySpread spread;
  int gan_width_divisor;  // --generator gan: the reference's widths 256 .. 2048 divided by this
};
// The one preset table. smoke: seconds, for CI. quick: minutes. default: the laptop CW10 run (multitask
// reaches ~95% after 10 epochs here; 30 leaves margin). paper: the appendix's values (finetune 250 epochs
// per task, multitask 500, 100 evaluation episodes) and the reference's constant learning rate.
// The CPU presets decay the learner's lr over each stage (train_loop.hpp): with a constant 1e-4, CW10
// multitask ended 89.6 / 88.1 / 99.3 % on seeds 1-3 (one task at 0 % in two of them), with the cosine
// 99.9 / 99.9 / 99.7 %.
// Generators: smoke a tiny U-net for a few steps; default the 1.05 M-parameter small U-net, 8k steps per
// stage plus 12k at the first (the reference: 10k plus 50k) at a 6x larger step size (with 5k steps at
// 3e-4 a CW10 run forgot push-wall entirely at the next stage), and DDIM with 50 steps for replay; paper the
// reference's U-net, steps, effective batch (32 x 2 accumulated) and lr, and full DDPM.
using LR = LrSchedule;
using P = Prediction;
using WN = WindowNorm;
using RS = ReplaySpread;
constexpr PresetRow kPresets[] = {
    {"smoke", 4, 1, 1, 2, LR::Cosine, "tiny", 20, 20, 8, 1e-3, Sampler::DDIM, 4, P::X0, WN::Task, RS::Anchor,
     16},
    {"quick", 100, 5, 5, 20, LR::Cosine, "small", 1000, 2000, 32, 3e-4, Sampler::DDIM, 20, P::X0, WN::Task,
     RS::Anchor, 1},
    {"default", 100, 30, 30, 100, LR::Cosine, "small", 8000, 12000, 32, 6e-4, Sampler::DDIM, 50, P::X0,
     WN::Task, RS::Anchor, 1},
    {"paper", 100, 250, 500, 100, LR::Constant, "paper", 10000, 50000, 64, 1e-4, Sampler::DDPM, 50,
     P::Epsilon, WN::None, RS::Free, 1},
};
}  // namespace

std::vector<std::string> preset_names() {
  std::vector<std::string> n;
  for (const auto& p : kPresets) n.push_back(p.name);
  return n;
}

int packnet_retrain_epochs(const RunConfig& c) {
  return c.packnet.retrain_epochs >= 0 ? c.packnet.retrain_epochs : (c.learner.epochs_per_stage + 1) / 2;
}

bool uses_generator(const std::string& method) {
  const MethodInfo* m = find_method_info(method);
  return m && m->generator;
}

int learner_threads(const RunConfig& c) {
  return uses_generator(c.method) ? std::max(1, c.threads / 2) : c.threads;
}

std::optional<GeneratorFamily> generator_family(const RunConfig& c) {
  if (!uses_generator(c.method)) return std::nullopt;
  return c.replay.generator;
}

CollectOptions demonstration_options(const RunConfig& cfg) {
  CollectOptions co;
  co.per_task = cfg.data.demos_per_task;
  co.seed = cfg.data.collect_seed;
  co.threads = cfg.threads;
  co.reset_obs = cfg.eval.reset_obs;
  return co;
}

RunConfig preset_config(const std::string& preset) {
  for (const auto& p : kPresets) {
    if (preset != p.name) continue;
    RunConfig c;
    c.preset = p.name;
    c.data.demos_per_task = p.demos_per_task;
    c.learner.epochs_per_stage = p.epochs_per_stage;
    c.learner.multitask_epochs = p.multitask_epochs;
    c.eval.episodes = p.eval_episodes;
    c.learner.lr_schedule = p.lr_schedule;
    c.replay.unet = p.unet;
    c.replay.gen_steps = p.gen_steps;
    c.replay.gen_warmup_steps = p.gen_warmup_steps;
    c.replay.gen_batch_size = p.gen_batch_size;
    c.replay.gen_lr = p.gen_lr;
    c.replay.sampler = p.sampler;
    c.replay.ddim_steps = p.ddim_steps;
    c.replay.prediction = p.prediction;
    c.replay.window_norm = p.window_norm;
    c.replay.spread = p.spread;
    for (int& w : c.replay.gan_hidden) w /= p.gan_width_divisor;
    return c;
  }
  std::string names;
  for (const auto& n : preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw std::runtime_error("--preset: unknown preset '" + preset + "'; valid: " + names);
}

void validate(const RunConfig& c) {
  auto positive = [](const char* field, long long v) {
    if (v <= 0)
      throw std::runtime_error(std::string(field) + ": expected a positive number, found " +
                               std::to_string(v));
  };
  const MethodInfo& method = method_info(c.method);  // throws for an unknown name
  positive("--batch-size", c.learner.batch_size);
  positive("--epochs", c.learner.epochs_per_stage);
  positive("--multitask-epochs", c.learner.multitask_epochs);
  if (c.learner.first_stage_epochs < 0)
    throw std::runtime_error("--first-stage-epochs: expected 0 (the same as --epochs) or more, found " +
                             std::to_string(c.learner.first_stage_epochs));
  positive("--eval-episodes", c.eval.episodes);
  positive("--demos-per-task", c.data.demos_per_task);
  positive("--threads", c.threads);
  positive("eval max_steps", c.eval.max_steps);
  if (c.keep_checkpoints < 0)
    throw std::runtime_error("--keep-checkpoints: expected a number >= 0, found " +
                             std::to_string(c.keep_checkpoints));
  if (!(c.ewc.lambda >= 0) || !std::isfinite(c.ewc.lambda))
    throw std::runtime_error("--ewc-lambda: expected a finite number >= 0, found " +
                             std::to_string(c.ewc.lambda));
  if (!(c.ewc.gamma >= 0 && c.ewc.gamma <= 1))
    throw std::runtime_error("--ewc-gamma: expected a number in [0, 1], found " +
                             std::to_string(c.ewc.gamma));
  if (!(c.packnet.first_prune >= 0 && c.packnet.first_prune < 1))
    throw std::runtime_error("--packnet-first-prune: expected a share in [0, 1), found " +
                             std::to_string(c.packnet.first_prune));
  if (!(c.packnet.prune >= 0 && c.packnet.prune < 1))
    throw std::runtime_error("--packnet-prune: expected a share in [0, 1), found " +
                             std::to_string(c.packnet.prune));
  if (c.packnet.retrain_epochs < -1)
    throw std::runtime_error("--packnet-retrain-epochs: expected -1 (half of --epochs) or more, found " +
                             std::to_string(c.packnet.retrain_epochs));
  if (!(c.replay.ratio > 0 && c.replay.ratio < 1))
    throw std::runtime_error("--replay-ratio: expected a number in (0, 1), found " +
                             std::to_string(c.replay.ratio));
  unet_layout(c.replay.unet);  // throws naming the valid layouts
  const bool stored_replay = c.replay.source != ReplaySource::Generator;
  const bool gan = c.replay.generator == GeneratorFamily::Gan;
  if (gan && !method.generator)
    throw std::runtime_error("--generator gan: only for a method with a generator (tdgr, dgr, cril); " +
                             c.method + " has none");
  if (gan && stored_replay)
    throw std::runtime_error(std::string("--replay ") + choice_name(c.replay.source) +
                             ": with --generator diffusion only (it stands in for the windows)");
  if (stored_replay && !method.window_replay)
    throw std::runtime_error(std::string("--replay ") + choice_name(c.replay.source) +
                             ": only for --method tdgr or dgr (it replays through their budget)");
  positive("--horizon", c.replay.horizon);
  positive("--gen-steps", c.replay.gen_steps);
  if (c.replay.gen_warmup_steps < 0) throw std::runtime_error("--gen-warmup-steps: expected 0 or more");
  positive("--gen-batch-size", c.replay.gen_batch_size);
  if (c.replay.gen_shards < 1 || c.replay.gen_shards > c.replay.gen_batch_size)
    throw std::runtime_error("--gen-shards: expected 1 to --gen-batch-size (" +
                             std::to_string(c.replay.gen_batch_size) + "), found " +
                             std::to_string(c.replay.gen_shards));
  positive("--diffusion-steps", c.replay.diffusion_steps);
  positive("--ddim-steps", c.replay.ddim_steps);
  if (c.replay.ddim_steps > c.replay.diffusion_steps)
    throw std::runtime_error("--ddim-steps: expected at most --diffusion-steps (" +
                             std::to_string(c.replay.diffusion_steps) + "), found " +
                             std::to_string(c.replay.ddim_steps));
  if (!(c.replay.gen_lr > 0)) throw std::runtime_error("--gen-lr: expected a positive number");
  if (!(c.learner.lr > 0)) throw std::runtime_error("--lr: expected a positive number");
  if (c.learner.hidden.empty()) throw std::runtime_error("learner.hidden: expected at least one layer");
  if (c.replay.gan_hidden.empty() ||
      *std::min_element(c.replay.gan_hidden.begin(), c.replay.gan_hidden.end()) < 1)
    throw std::runtime_error("replay.gan_hidden: expected at least one positive width");
  for (int h : c.learner.hidden) positive("learner.hidden", h);
}

// to_json and config_from_json walk the field table (config_fields.cpp).

}  // namespace tdgr
