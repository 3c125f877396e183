#pragma once
// Epochs of minibatch training of the learner: every epoch visits each sample once in a fresh seeded
// order (the last batch may be smaller, as PyTorch's DataLoader without drop_last).
//
// The learning rate either stays at the learner's (the reference's) or follows a half cosine from it to 0
// over the call's steps. The cosine is there because a constant 1e-4 with batch 32 ends a stage wherever
// the last minibatches left the weights: CW10 multitask runs with constant lr ended with one task at 0 %
// (hammer on seed 1, push-back on seed 2) and every other task at 96-100 %, a deterministic policy
// parked on the wrong side of one decision. Each call starts again from the full lr (a warm restart per
// stage) and leaves the learner's lr as it found it.
#include <cstdint>
#include <functional>
#include <string>

#include "trainer/choices.hpp"  // LrSchedule
#include "trainer/learner.hpp"
#include "trainer/samples.hpp"

namespace tdgr {

struct EpochReport {
  int epoch = 0;  // 1-based
  int epochs = 0;
  double mean_loss = 0;
  long steps = 0;  // optimiser steps so far in this call
};

// The rate of step k of total under the schedule, from base.
double scheduled_lr(LrSchedule schedule, double base, long step, long total);

// A term added to every minibatch's loss (a regulariser such as oEWC's): adds its gradient to the learner's
// params()' grad and returns its value. With one, a step is compute_gradients, the term, then Adam.
using LossTerm = std::function<double(Learner&)>;

// Called after every optimizer step (PackNet puts its frozen weights back there).
using AfterStep = std::function<void(Learner&)>;

// Returns the mean loss of the last epoch (with the extra term's value). on_epoch is called after every
// epoch.
double train_epochs(Learner& learner, const SampleSet& data, int epochs, int batch_size, std::uint64_t seed,
                    const std::function<void(const EpochReport&)>& on_epoch = {},
                    LrSchedule schedule = LrSchedule::Constant, const LossTerm& extra_term = {},
                    const AfterStep& after_step = {});

}  // namespace tdgr
