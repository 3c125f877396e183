#pragma once
// The behavioural-cloning learner of the paper: an MLP 49 -> 512 x 4 -> 4 with ReLU and a linear output
// (815,620 parameters), trained with MSE and Adam. Its single-input forward for evaluation and export is
// the runtime's mlp_forward on these very tensors (view()).
#include <cstdint>
#include <vector>

#include "runtime/mlp.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/linear.hpp"

namespace tdgr {

struct LearnerConfig {
  int input_dim = 49;
  std::vector<int> hidden{512, 512, 512, 512};
  int output_dim = 4;
  double lr = 1e-4;
};

class Learner {
 public:
  Learner(const LearnerConfig& cfg, std::uint64_t seed);
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Fresh weights from seed and a fresh optimiser state.
  void reset(std::uint64_t seed);

  // One Adam step on a batch (rows are samples); returns the batch's mean squared error.
  float train_step(const nn::Matrix<float>& x, const nn::Matrix<float>& target);
  // Batched forward (rows are samples), for labelling generated states and for losses.
  void predict(const nn::Matrix<float>& x, nn::Matrix<float>& y);

  MlpView view() const;
  nn::ParamList<float> params();
  nn::Adam<float>& optimizer() { return adam_; }
  long long num_params();
  const LearnerConfig& config() const { return cfg_; }

 private:
  void forward(const nn::Matrix<float>& x);

  LearnerConfig cfg_;
  std::vector<nn::Linear<float>> layers_;
  nn::ReLU relu_;
  nn::Adam<float> adam_;
  // Buffers reused across steps: pre-activations z[l], activations h[l] (h[0] is a copy-free input).
  std::vector<nn::Matrix<float>> z_, h_, dh_;
  nn::Matrix<float> dz_;
};

}  // namespace tdgr
