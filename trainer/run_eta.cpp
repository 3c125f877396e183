#include "trainer/run_eta.hpp"

#include <algorithm>

namespace tdgr {

namespace {
// Priors, measured on this machine (default preset, 2 cores): the learner on one core at about 24 k
// samples a second (4.8 MFLOP a sample and epoch), the small U-net at about 60 steps a second on the
// other, DDIM-50 replay at about 4000 states a second, evaluation at about 48 episodes a second.
constexpr double kLearnerPrior = 24000, kGeneratorPrior = 60, kReplayPrior = 4000, kEvalPrior = 48;
}  // namespace

void RunEta::learner_at(double fraction, double t) {
  const double dt = t - train_start_;
  if (dt > 1 && current_ < static_cast<int>(work_.size()))
    live_learner_ = fraction * work_[static_cast<size_t>(current_)].learner_samples / dt;
}

void RunEta::generator_at(double steps_done, double t) {
  const double dt = t - train_start_;
  if (dt > 1) live_generator_ = steps_done / dt;
}

void RunEta::stage_done(int stage, double replay_s, double learner_s, double generator_s, double eval_s) {
  const StageWork& w = work_[static_cast<size_t>(stage)];
  learner_work_ += w.learner_samples, learner_s_ += learner_s;
  if (generator_s > 0) gen_work_ += w.generator_steps, gen_s_ += generator_s;
  if (replay_s > 0) replay_work_ += w.replay_states, replay_s_ += replay_s;
  eval_work_ += w.eval_episodes, eval_s_ += eval_s;
  current_ = stage + 1;
  stage_started();
}

double RunEta::rate(double work, double seconds, double live, double prior) const {
  if (seconds > 1 && work > 0) return work / seconds;
  return live > 0 ? live : prior;
}

double RunEta::predicted(int stage) const {
  const StageWork& w = work_[static_cast<size_t>(stage)];
  const double learner = w.learner_samples / rate(learner_work_, learner_s_, live_learner_, kLearnerPrior);
  const double gen = w.generator_steps / rate(gen_work_, gen_s_, live_generator_, kGeneratorPrior);
  const double replay = w.replay_states / rate(replay_work_, replay_s_, 0, kReplayPrior);
  const double eval = w.eval_episodes / rate(eval_work_, eval_s_, 0, kEvalPrior);
  return replay + (concurrent_ ? std::max(learner, gen) : learner + gen) + eval;
}

double RunEta::remaining(int stage, double elapsed) const {
  double left = std::max(0.0, predicted(stage) - elapsed);
  for (int s = stage + 1; s < static_cast<int>(work_.size()); ++s) left += predicted(s);
  return left;
}

}  // namespace tdgr
