#pragma once
// What the generative-replay methods (tdgr, dgr, cril) share: the replay sampler's options, labelling
// generated states with the previous learner, training several models at once, and thread-safe
// progress reports.
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/replay/window_generator.hpp"
#include "trainer/samples.hpp"

namespace tdgr {

// The sampler the run asks for (--sampler, --ddim-steps), on cfg.threads threads, seeded per stage.
diffusion::SampleOptions replay_sample_options(const RunConfig& cfg, int stage);
// The x0 clamp of standardised windows, in standard deviations of the task's channel.
constexpr double kStandardizedClipRange = 5.0;
// The generators' diffusion process and training (--diffusion-steps, --gen-lr, --gen-batch-size,
// --prediction, --window-norm).
GeneratorTraining replay_generator_training(const RunConfig& cfg);

// Labels rows [first, s.size()) of s, replayed learner inputs, with the previous learner's raw outputs
// as targets (the paper's algorithm 1), each row as it would be labelled in a set of the replay alone.
void label_replayed(Learner& learner, SampleSet& s, Eigen::Index first);

// The replay phase's progress record: the replayed tasks, the stage's real pairs and the generated
// states added to them (each method adds its own fields).
json::Value replay_record(const std::vector<int>& replayed, long long real_pairs, long long generated_states);

// Runs every job at once, the first on the calling thread and each other on a thread of its own, and
// waits for all; then rethrows the first job's exception, if any.
void run_concurrently(const std::vector<std::function<void()>>& jobs);

// The stage context's callbacks behind one mutex, for jobs that report from several threads.
class StageReporter {
 public:
  explicit StageReporter(StageContext& ctx) : ctx_(ctx) {}
  void epoch(const char* phase, const EpochReport& r);
  // A generator-style progress report: steps done of steps, and the mean loss since the last one.
  void steps(const char* what, long done, long total, double loss);
  void phase(const char* phase, const json::Value& fields, const std::string& status);

 private:
  StageContext& ctx_;
  std::mutex mu_;
};

// Learner epochs of a stage: --first-stage-epochs at the first (when set), --epochs at the others.
int stage_learner_epochs(const RunConfig& cfg, int stage);
// The base of the replay methods (t-DGR, DGR, CRIL, and their GAN rows): a stage's learner epochs are
// stage_learner_epochs'.
class ReplayMethod : public Method {
 public:
  int learner_epochs(const RunConfig& cfg, int stage) const override {
    return stage_learner_epochs(cfg, stage);
  }
};
// Generator training steps of a stage: --gen-steps, plus --gen-warmup-steps at the first.
long stage_generator_steps(const RunConfig& cfg, int stage);

// The stage's learner training on `samples` (the same for every method), as a job for
// run_concurrently; it records its wall time in ctx.learner_s.
std::function<void()> learner_job(StageContext& ctx, const SampleSet& samples, StageReporter& report);

// Figure 4's probe: at most this many real windows (or start states) per task, the same ones and the
// same noise after every stage so that the rows compare.
constexpr int kProbeWindows = 256;
constexpr std::uint64_t kProbeSeed = 0x70726f6265ull;
// Indices 0 .. N - 1 of every trajectory of the data set.
std::vector<int> every_trajectory(const Dataset& data);

// Wall seconds of f().
double timed(const std::function<void()>& f);

}  // namespace tdgr
