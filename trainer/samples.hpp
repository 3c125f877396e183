#pragma once
// Learner training pairs: inputs (observation and one-hot, 49 numbers) and target actions.
#include <vector>

#include "trainer/dataset.hpp"
#include "trainer/nn/tensor.hpp"

namespace tdgr {

struct SampleSet {
  nn::Matrix<float> inputs;   // N x 49
  nn::Matrix<float> targets;  // N x 4
  Eigen::Index size() const { return inputs.rows(); }
};

// Every (observation, action) pair of the chosen trajectories, with the one-hot of each task's CW10 index,
// followed by `extra_rows` zero rows for the caller to fill (a replay's labelled states: allocating the
// set once at its final size keeps a second copy of it out of the stage's peak memory).
SampleSet make_samples(const Dataset& ds, const std::vector<int>& trajectories, Eigen::Index extra_rows = 0);
// The number of pairs make_samples gives for these trajectories (without extra rows).
Eigen::Index count_samples(const Dataset& ds, const std::vector<int>& trajectories);

// Appends b's rows to a (any widths, the same in both).
void append_samples(SampleSet& a, const SampleSet& b);

}  // namespace tdgr
