#pragma once
// The behavioural-cloning learner of the paper: an MLP 49 -> 512 x 4 -> 4 with ReLU and a linear output
// (815,620 parameters), trained with MSE and Adam. Its single-input forward for evaluation and export is
// the runtime's mlp_forward on these very tensors (view()).
//
// Training runs on the learner's own kernels (learner.cpp): activations are kept feature-major for the
// forward products, bias and ReLU are applied in the products' epilogues, and Adam updates a group of
// weight rows as soon as their gradient is computed, from a small scratch (so train_step leaves
// Param::grad untouched; compute_gradients() fills it). Buffers are allocated at construction and when
// the batch first grows, never in a steady state. With threads = 2, each of two persistent threads owns
// half of the rows of every layer: its rows of the forward products, of the weight gradients and of Adam,
// and the part of dx summed over its rows of W. dx is always summed that way, as two fixed halves added
// in a fixed order, and every other sum is whole and in order, so every element gets the same arithmetic
// whatever the thread count: results are bit-identical on every run and for 1, 2 or more threads.
#include <cstdint>
#include <memory>
#include <vector>

#include "tdgr/mlp.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/linear.hpp"

namespace tdgr {

struct LearnerConfig {
  int input_dim = 49;
  std::vector<int> hidden{512, 512, 512, 512};
  int output_dim = 4;
  double lr = 1e-4;
  // Threads that train_step and predict run on: the caller's and threads - 1 workers, created once.
  int threads = 1;
  // With threads > 1: run each step on all threads or on the caller's alone, whichever has been faster
  // in recent steps (one step in 16 tries the other). The results are bit-identical either way; this only
  // keeps a loaded machine, where a worker waits for a core, from making the step slower than one thread.
  bool adaptive_threads = false;
};

// Accumulated wall time of the steps' parts on the calling thread (enable_timing): the forward with the
// loss, and the backward with the Adam updates fused into it.
struct LearnerTiming {
  double forward_s = 0, backward_s = 0;
  long long steps = 0;
};

class Learner {
 public:
  Learner(const LearnerConfig& cfg, std::uint64_t seed);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Fresh weights from seed and a fresh optimiser state.
  void reset(std::uint64_t seed);

  // One Adam step on a batch (rows are samples); returns the batch's mean squared error.
  float train_step(const nn::Matrix<float>& x, const nn::Matrix<float>& target);
  // The same batch's loss and gradients, written to params()[i]->grad, with no update.
  float compute_gradients(const nn::Matrix<float>& x, const nn::Matrix<float>& target);
  // Batched forward (rows are samples), for labelling generated states and for losses.
  void predict(const nn::Matrix<float>& x, nn::Matrix<float>& y);
  // Rows [first, first + count) of x into the same rows of y (y already x.rows() x output_dim), each as
  // predict would give it for those rows alone.
  void predict_rows(const nn::Matrix<float>& x, Eigen::Index first, Eigen::Index count, nn::Matrix<float>& y);

  MlpView view() const;
  nn::ParamList<float> params();
  nn::Adam<float>& optimizer() { return adam_; }
  long long num_params();
  const LearnerConfig& config() const { return cfg_; }

  void enable_timing(bool on);
  LearnerTiming timing() const;

 private:
  class Engine;
  float step(const nn::Matrix<float>& x, const nn::Matrix<float>& target, bool update);

  LearnerConfig cfg_;
  std::vector<nn::Linear<float>> layers_;
  nn::Adam<float> adam_;
  std::unique_ptr<Engine> engine_;
};

}  // namespace tdgr
