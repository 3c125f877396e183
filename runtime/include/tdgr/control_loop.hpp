#pragma once
// The control loop: observation -> controller -> action -> env step, for at most max_steps steps.
// An episode succeeds at its first successful step (Meta-World's info['success'] at any step).
#include <cstdint>

#include "tdgr/expert.hpp"
#include "tdgr/mlp.hpp"
#include "tdgr/task.hpp"

namespace tdgr {

// Anything that maps the task's current observation to an action. act() must not allocate.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void act(const Task& task, double action[kActionDim]) = 0;
};

class ExpertController final : public Controller {
 public:
  explicit ExpertController(ExpertFn expert) : expert_(expert) {}
  void act(const Task& task, double action[kActionDim]) override { expert_(task.observation(), action); }

 private:
  ExpertFn expert_;
};

// A policy network: learner input (observation and one-hot) -> raw action. The task clips the action.
// Scratch is owned by the caller and sized by MlpView::scratch_floats(). owner_limit: the task's
// limit in a view with PackNet's owner masks (mlp.hpp).
class PolicyController final : public Controller {
 public:
  PolicyController(const MlpView& view, float* scratch, int owner_limit = kEveryOwner)
      : view_(view), scratch_(scratch), owner_limit_(owner_limit) {}
  void act(const Task& task, double action[kActionDim]) override {
    float in[kInputDim], out[kActionDim];
    task.learner_input(in);
    mlp_forward(view_, in, out, scratch_, owner_limit_);
    for (int i = 0; i < kActionDim; ++i) action[i] = out[i];
  }

 private:
  MlpView view_;
  float* scratch_;
  int owner_limit_;
};

struct EpisodeResult {
  bool success = false;
  int steps = 0;             // steps taken; the successful step is the last one when stop_at_success
  std::uint32_t faults = 0;  // Fault bits seen during the episode (reset included)
};

struct EpisodeOptions {
  int max_steps = 200;
  bool stop_at_success = true;
};

// Runs one episode from reset(seed). If on_step is given it is called before every step with the
// observation and the action about to be applied (used to record demonstrations).
template <class OnStep>
EpisodeResult run_episode(Task& task, Controller& controller, std::uint64_t seed, const EpisodeOptions& opt,
                          OnStep&& on_step) {
  EpisodeResult r;
  task.reset(seed);
  r.faults = task.episode_faults();
  double action[kActionDim];
  for (int t = 0; t < opt.max_steps && !task.frozen(); ++t) {
    controller.act(task, action);
    on_step(task.observation(), action);
    const StepResult s = task.step(action);
    r.faults |= s.faults;
    r.steps = t + 1;
    if (s.success) {
      r.success = true;
      if (opt.stop_at_success) break;
    }
  }
  return r;
}

inline EpisodeResult run_episode(Task& task, Controller& controller, std::uint64_t seed,
                                 const EpisodeOptions& opt = {}) {
  return run_episode(task, controller, seed, opt, [](const double*, const double*) {});
}

}  // namespace tdgr
