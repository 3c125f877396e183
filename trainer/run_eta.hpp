#pragma once
// The progress line's "run time left": the known work of every remaining stage (learner epochs x
// samples, generator steps, replayed states, evaluation episodes) at the rates measured so far. The
// learner and the generator of the replay methods run side by side, so a stage's training takes the
// longer of the two. Before a rate has been measured it is taken from the running stage (live), and
// before that from a prior measured on this 2-core machine.
#include <utility>
#include <vector>

namespace tdgr {

struct StageWork {
  double learner_samples = 0;  // pairs x epochs
  double generator_steps = 0;
  double replay_states = 0;
  double eval_episodes = 0;
};

class RunEta {
 public:
  RunEta(std::vector<StageWork> work, bool concurrent) : work_(std::move(work)), concurrent_(concurrent) {}

  // Live: the current stage's replay finished at `t` seconds since the stage started.
  void replay_done(double t) { train_start_ = t; }
  // Live: so much learner (or generator) work done by `t` seconds since the stage started.
  void learner_at(double fraction, double t);
  void generator_at(double steps_done, double t);
  // A finished stage's measured parts.
  void stage_done(int stage, double replay_s, double learner_s, double generator_s, double eval_s);
  void stage_started() {
    train_start_ = 0;
    live_learner_ = live_generator_ = 0;
  }

  // Seconds left in the run, `elapsed` seconds into stage `stage`.
  double remaining(int stage, double elapsed) const;
  double predicted(int stage) const;

 private:
  double rate(double work, double seconds, double live, double prior) const;
  std::vector<StageWork> work_;
  bool concurrent_;
  // measured totals over finished stages
  double learner_work_ = 0, learner_s_ = 0, gen_work_ = 0, gen_s_ = 0, replay_work_ = 0, replay_s_ = 0,
         eval_work_ = 0, eval_s_ = 0;
  double train_start_ = 0, live_learner_ = 0, live_generator_ = 0;  // live rates (work per second)
  int current_ = 0;
};

}  // namespace tdgr
