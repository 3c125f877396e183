#pragma once
// Epochs of minibatch training of the learner: every epoch visits each sample once in a fresh seeded
// order (the last batch may be smaller, as PyTorch's DataLoader without drop_last).
#include <cstdint>
#include <functional>

#include "trainer/learner.hpp"
#include "trainer/samples.hpp"

namespace tdgr {

struct EpochReport {
  int epoch = 0;  // 1-based
  int epochs = 0;
  double mean_loss = 0;
  long steps = 0;  // optimiser steps so far in this call
};

// Returns the mean loss of the last epoch. on_epoch is called after every epoch.
double train_epochs(Learner& learner, const SampleSet& data, int epochs, int batch_size, std::uint64_t seed,
                    const std::function<void(const EpochReport&)>& on_epoch = {});

}  // namespace tdgr
