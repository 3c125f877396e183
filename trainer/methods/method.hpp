#pragma once
// A continual-learning method: what it does with each stage of the stream. The protocol (run.cpp) owns
// the stream, the learner, evaluation, metrics and checkpoints; a method only learns.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "trainer/checkpoint.hpp"
#include "trainer/dataset.hpp"
#include "trainer/learner.hpp"
#include "trainer/regularizers/packnet_masks.hpp"
#include "trainer/replay/replay_fidelity.hpp"
#include "trainer/run_config.hpp"
#include "trainer/stream.hpp"
#include "trainer/train_loop.hpp"

namespace tdgr {

struct StageContext {
  const RunConfig& config;
  const Dataset& data;
  const std::vector<Stage>& stages;
  int stage = 0;  // index of the stage to learn
  Learner& learner;
  // Reports a learner epoch (progress line and log).
  std::function<void(const char* phase, const EpochReport&)> on_epoch;
  // Records a phase's numbers in progress.jsonl and shows `status` on the progress line.
  std::function<void(const char* phase, const json::Value& fields, const std::string& status)> on_phase;
  // Wall seconds of the stage's parts, filled in by methods that have them. The learner and the
  // generator train at the same time on two threads, so these may sum to more than the stage's time.
  double replay_s = 0, learner_s = -1, generator_s = 0;
};

class Method {
 public:
  virtual ~Method() = default;
  // The stream this method learns (multitask replaces the benchmark's stream with one stage).
  virtual std::vector<Stage> stream(const RunConfig& cfg, const Dataset& data) const;
  virtual void learn_stage(StageContext& ctx) = 0;
  // CW10 indices to evaluate after the stage (default: all ten).
  virtual std::vector<int> eval_tasks(const std::vector<Stage>& stages, int stage) const;
  // Learner epochs of a stage (for the time-left estimate; learn_stage trains that many).
  virtual int learner_epochs(const RunConfig& cfg, int /*stage*/) const {
    return cfg.learner.epochs_per_stage;
  }
  // After a stage: the diffusion generator's average loss on each task's real data (the paper's figure
  // 4), NaN for tasks it has not seen; empty for methods without a diffusion generator.
  virtual std::vector<double> generator_losses(const Dataset& /*data*/) { return {}; }
  // Whether replay_fidelity measures anything (the run then collects held-out demonstrations for it).
  virtual bool measures_fidelity() const { return false; }
  // After a stage: the replay fidelity (replay/replay_fidelity.hpp) of every task the generator would
  // replay next, against held-out real trajectories; empty for methods without a window generator.
  virtual std::vector<TaskFidelity> replay_fidelity(const Dataset& /*data*/, const Dataset& /*held_out*/) {
    return {};
  }
  // What the learner's forward needs to act for each task (PackNet's owner masks; valid until the next
  // learn_stage or load_state); empty: the whole network for every task.
  virtual PolicyMasks policy_masks() const { return {}; }
  // Method state beyond the learner, for checkpoints.
  virtual std::vector<ModelState> save_state() { return {}; }
  virtual void load_state(const std::vector<ModelState>& /*models*/, const std::string& /*source*/) {}
};

// The method cfg.method names (methods/method_registry.hpp), set up for cfg; throws for an unknown name.
std::unique_ptr<Method> make_method(const RunConfig& cfg);

// The seed of a stage's learner training (shuffling), independent of what ran before: a resumed run
// draws exactly what an uninterrupted one did.
std::uint64_t stage_seed(const RunConfig& cfg, int stage, const char* what);

}  // namespace tdgr
