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
};

class Method {
 public:
  virtual ~Method() = default;
  // The stream this method learns (multitask replaces the benchmark's stream with one stage).
  virtual std::vector<Stage> stream(const RunConfig& cfg, const Dataset& data) const;
  virtual void learn_stage(StageContext& ctx) = 0;
  // CW10 indices to evaluate after the stage (default: all ten).
  virtual std::vector<int> eval_tasks(const std::vector<Stage>& stages, int stage) const;
  // Whether each stage's own task is judged by its own fresh learner (the single-task reference).
  virtual bool single_task() const { return false; }
  // Method state beyond the learner, for checkpoints.
  virtual std::vector<ModelState> save_state() { return {}; }
  virtual void load_state(const std::vector<ModelState>& /*models*/, const std::string& /*source*/) {}
};

// finetune, multitask or single; throws for an unknown name.
std::unique_ptr<Method> make_method(const std::string& name);

// The seed of a stage's learner training (shuffling), independent of what ran before: a resumed run
// draws exactly what an uninterrupted one did.
std::uint64_t stage_seed(const RunConfig& cfg, int stage, const char* what);

}  // namespace tdgr
