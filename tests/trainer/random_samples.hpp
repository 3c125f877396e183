#pragma once
// Learner training data for the regulariser tests: n random (49-input, 4-target) pairs in [-1, 1], and a
// small fast learner of the given widths.
#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/learner.hpp"
#include "trainer/samples.hpp"

namespace tdgr::test {

inline SampleSet random_samples(int n, Rng& rng) {
  SampleSet s;
  s.inputs.resize(n, 49);
  s.targets.resize(n, 4);
  for (Eigen::Index i = 0; i < s.inputs.size(); ++i)
    s.inputs.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  for (Eigen::Index i = 0; i < s.targets.size(); ++i)
    s.targets.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return s;
}

inline LearnerConfig small_learner(std::vector<int> hidden) {
  LearnerConfig c;
  c.hidden = std::move(hidden);
  c.lr = 1e-2;
  return c;
}

}  // namespace tdgr::test
