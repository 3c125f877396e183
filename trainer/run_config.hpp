#pragma once
// The fully resolved configuration of a training run: a preset from the one preset table, then the
// command line's overrides. Written to RUN_DIR/config.json and stored in every checkpoint.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trainer/choices.hpp"
#include "trainer/collect.hpp"
#include "trainer/json.hpp"

namespace tdgr {

// Its nesting is config.json's: `cfg.learner.lr` is `"learner": {"lr": ...}`, and the one table of the
// fields (config_fields.cpp) names each member with its section and key, its flag and its help.

// The demonstrations a run learns from.
struct DataSettings {
  std::string path;  // empty: collect into RUN_DIR/demos.tdgrd
  int demos_per_task = 100;
  std::uint64_t collect_seed = 1;  // collection seed: the same data for every run seed, as the paper
  std::string fnv1a64;             // FNV-1a 64 of the dataset file, filled in when the data is known
};

// The learner (the paper's: 49 -> 512 x 4 -> 4, Adam 1e-4, batch 32).
struct LearnerSettings {
  std::vector<int> hidden{512, 512, 512, 512};
  double lr = 1e-4;
  int batch_size = 32;
  // constant: the reference's; cosine: each stage's learner lr falls from lr to 0 over its steps
  // (train_loop.hpp says why)
  LrSchedule lr_schedule = LrSchedule::Constant;
  int epochs_per_stage = 30;  // finetune, single (and the continual methods' learner)
  int multitask_epochs = 30;
  // The replay methods' learner epochs at the first stage, which alone has no generated data and so a
  // tenth of a later stage's samples at r = 0.9; 0: --epochs. The generator's warm-up runs beside it, so
  // more epochs here cost no wall time until the learner outlasts the warm-up.
  int first_stage_epochs = 0;
};

// oEWC (trainer/regularizers/ewc_penalty.hpp): the penalty's multiplier lambda (the paper's 10^2; the
// reference's code runs 400) and the online decay gamma of the running Fisher (the reference's 0 anchors
// only the last stage; the paper names none, and 1 keeps every stage's importance).
struct EwcSettings {
  double lambda = 100;
  double gamma = 1;
};

// PackNet (trainer/regularizers/packnet_masks.hpp): the share of each layer's free weights pruned after
// the first stage and after every later one (the reference's 0.5 and 0.75), and the epochs of retraining
// after the pruning (-1: half of --epochs, the paper's 125 after 250).
struct PacknetSettings {
  double first_prune = 0.5;
  double prune = 0.75;
  int retrain_epochs = -1;
  // which weights act for a task: task (those of the stages up to the one that learnt it; PackNet as
  // published) | whole (all weights learnt so far for every task: the reference's eval(9) quirk)
  PacknetEval eval = PacknetEval::Task;
};

struct EvalSettings {
  int episodes = 100;
  int max_steps = 200;
  // the tasks' first observation, in collection and evaluation; a given dataset must have been collected so.
  // Meta-World's (the previous episode's last frame) since issue 20's scenes: a policy learnt so keeps its
  // success from either kind of start, one learnt from fresh starts does not (README, Demonstrations)
  ResetObs reset_obs = ResetObs::metaworld;
};

// Generative replay (tdgr, dgr, cril): the generated share of the learner's data, the generator and its
// training, and the replay sampler.
struct ReplaySettings {
  double ratio = 0.9;
  std::string unet = "small";     // tiny | small | small-skip | quarter | paper (replay/window_generator.hpp)
  int horizon = 16;               // window length H
  long gen_steps = 5000;          // generator training steps per stage
  long gen_warmup_steps = 10000;  // added to the first stage's
  int gen_batch_size = 32;
  // 1: a step is one pass over the batch; S: S shards, each a whole pass on one core (GeneratorTraining)
  int gen_shards = 1;
  double gen_lr = 1e-4;
  int diffusion_steps = 1000;  // T
  Sampler sampler = Sampler::DDIM;
  int ddim_steps = 50;
  Prediction prediction = Prediction::X0;  // epsilon is the reference's (gaussian_diffusion.hpp says why)
  // task: standardise each task's windows per channel before diffusion (replay/task_standardizer.hpp);
  // none: raw states (the reference, and every run made before the option existed)
  WindowNorm window_norm = WindowNorm::Task;
  // anchor: rescale each replayed task's generated windows to the variety its real data had
  // (replay/spread_anchor.hpp); free: as sampled (the reference, and every run before the option)
  ReplaySpread spread = ReplaySpread::Anchor;
  // generator: replay what the generator generates (the methods); oracle: replay stored real
  // trajectories of the earlier tasks through the same budget and labelling, a diagnostic ceiling
  ReplaySource source = ReplaySource::Generator;
  // the generator family of tdgr, dgr and cril: diffusion (the paper's) | gan (the WGAN-GP of its GAN
  // rows, trainer/gan/wgan_gp.hpp, trained for gen_steps critic steps per stage)
  GeneratorFamily generator = GeneratorFamily::Diffusion;
  std::vector<int> gan_hidden{256, 512, 1024, 2048};  // the GAN generator's widths (the reference's)
};

struct RunConfig {
  Benchmark benchmark = Benchmark::CW10;
  std::string method = "finetune";  // a name of methods/method_registry.hpp
  std::string preset = "default";
  std::uint64_t seed = 1;
  int threads = 2;
  DataSettings data;
  LearnerSettings learner;
  EwcSettings ewc;
  PacknetSettings packnet;
  // checkpoints kept in RUN_DIR/checkpoints: the newest N (2 keeps the fallback for a torn newest
  // one; `tdgr export --stage K` needs K's); 0 keeps every stage's
  int keep_checkpoints = 0;
  EvalSettings eval;
  ReplaySettings replay;
  // forward transfer's single-task reference: a `--method single` run directory (optional)
  std::string reference_run;
};

// The names of the presets, in the order of the table: smoke, quick, default, paper.
std::vector<std::string> preset_names();
// The preset's values for everything a preset sets; throws for an unknown name listing the valid ones.
RunConfig preset_config(const std::string& preset);
// Whether the method trains a generator (tdgr, dgr, cril): its registry row says
// (methods/method_registry.hpp); false for a name that is no method.
bool uses_generator(const std::string& method);
// The learner's threads: all of --threads for a method without a generator; for one with a generator,
// which trains beside the learner, half of them (at least 1), the generator's team the rest. Neither
// split changes a result (both are bit-identical on every thread count); on 2 threads it is 1 and 1.
int learner_threads(const RunConfig& c);
// The run's generator family for a method with a generator (tdgr, dgr, cril); none otherwise.
std::optional<GeneratorFamily> generator_family(const RunConfig& c);
// PackNet's retraining epochs of a stage: packnet_retrain_epochs, or half of --epochs (rounded up) for -1.
int packnet_retrain_epochs(const RunConfig& c);

// The collection of the demonstrations a run asks for when it names no --data file: its data section's
// count and seed, its threads and its evaluation's reset observation.
CollectOptions demonstration_options(const RunConfig& cfg);

// Throws std::runtime_error naming the field for any value out of range.
void validate(const RunConfig& cfg);

json::Value to_json(const RunConfig& cfg);
RunConfig config_from_json(const json::Value& v);

}  // namespace tdgr
