#pragma once
// Online EWC's anchor (Schwarz et al. 2018, the paper's oEWC): after a stage, the learner's diagonal
// empirical Fisher on that stage's data is folded into a running one, F <- gamma F + F_stage, and the
// weights are remembered, theta* <- theta. Every later minibatch adds
//     lambda * sum_i F_i (theta_i - theta*_i)^2
// to its loss (the reference's form, without the 1/2), whose gradient is 2 lambda F (theta - theta*).
// The Fisher is the reference's: one in-order pass over the stage's data in minibatches, the mean over
// minibatches of the squared minibatch gradient of the mean squared error. gamma = 0 is the reference's
// code (it resets the Fisher and anchors only the last stage); gamma = 1 keeps every stage's importance.
#include <vector>

#include "trainer/checkpoint.hpp"
#include "trainer/learner.hpp"
#include "trainer/samples.hpp"

namespace tdgr {

// The learner's empirical diagonal Fisher on data, one matrix per parameter tensor (params() order).
std::vector<nn::Matrix<float>> empirical_fisher(Learner& learner, const SampleSet& data, int batch_size);

class EwcPenalty {
 public:
  bool active() const { return !fisher_.empty(); }
  // After a stage: F <- gamma F + Fisher(data), theta* <- the learner's weights.
  void consolidate(Learner& learner, const SampleSet& data, int batch_size, double gamma);
  // lambda sum F (theta - theta*)^2 at the learner's weights (0 before the first consolidation). Throws
  // if the tensors are not the learner's shapes (a checkpoint of another learner).
  double value(Learner& learner, double lambda) const;
  // The same value; adds its gradient to the learner's params()' grad.
  double add_gradient(Learner& learner, double lambda) const;

  // For checkpoints: "ewc/fisher" and "ewc/anchor", tensors named as the learner's.
  std::vector<ModelState> save_state() const;
  void load_state(const std::vector<ModelState>& models, const std::string& source);

  const std::vector<nn::Param<float>>& fisher() const { return fisher_; }
  const std::vector<nn::Param<float>>& anchor() const { return anchor_; }

 private:
  void check_shapes(Learner& learner) const;

  std::vector<nn::Param<float>> fisher_, anchor_;  // value holds the numbers; grad unused
};

}  // namespace tdgr
