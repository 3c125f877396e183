#pragma once
// The GAN generators of the paper's ablation (its GAN rows; tdgr-reference.md section 5), a Wasserstein
// GAN with gradient penalty (Gulrajani et al. 2017) over single states, conditioned on the task one-hot
// and (t-DGR) on the state's trajectory timestep:
//   generator  [z (100), one-hot (10), time embedding (100)] -> 256 -> 512 -> 1024 -> 2048 -> 39, each
//              hidden layer Linear, BatchNorm (all but the first; eps 0.8, the reference's positional
//              argument that PyTorch reads as eps), LeakyReLU 0.2; tanh output;
//   critic     [state (39), one-hot (10), time embedding (100)] -> 512 -> 256 -> 1, LeakyReLU 0.2;
//   time       sinusoid (100) -> 400 -> Mish -> 100, one embedding per network;
//   loss       critic: mean D(fake) - mean D(real) + lambda mean_b (|dD/dx (x_b)| - 1)^2 at
//              x_b = a real_b + (1 - a) fake_b, a ~ U(0, 1) per sample (lambda 10); generator: -mean D(fake),
//              once every n_critic (5) critic steps with the same z; Adam lr 1e-4, betas (0, 0.9).
//
// The gradient penalty needs the critic's input gradient g = dD/dx and the derivative of |g| with
// respect to the critic's weights. With pre-activations a_l, slopes s_l = LeakyReLU'(a_l) (1 or 0.2,
// constant almost everywhere), W_1x the first layer's columns of the state and w_o the output row:
//   v_L = s_L . w_o,  v_l = s_l . (W_{l+1}^T v_{l+1}),  g = W_1x^T v_1.
// With u = dP/dg = 2 (|g| - 1) g / |g| for P = (|g| - 1)^2, the adjoints run the other way:
//   dP/dW_1x = v_1 u^T,  q_1 = s_1 . (W_1x u),  dP/dW_{l+1} = v_{l+1} q_l^T,  q_{l+1} = s_{l+1} . (W_{l+1}
//   q_l), dP/dw_o = q_L;
// the biases, the condition columns and the time embedding reach P only through the slopes, so their
// derivative is 0 almost everywhere. tests/trainer/test_wgan_gp.cpp checks all of it against central
// differences in double precision.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/dataset.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/batch_norm1d.hpp"
#include "trainer/nn/embedding.hpp"
#include "trainer/nn/linear.hpp"
#include "trainer/replay/windows.hpp"

namespace tdgr::gan {

struct GanConfig {
  int state_dim = 39;
  int num_tasks = 10;
  int noise_dim = 100;
  bool time_conditioned = false;
  int time_dim = 100, time_hidden = 400;
  std::vector<int> generator_hidden{256, 512, 1024, 2048};
  std::vector<int> critic_hidden{512, 256};
  double bn_eps = 0.8;
  double slope = 0.2;
  double gp_lambda = 10;
  int critic_steps = 5;  // n_critic
  double lr = 1e-4, beta1 = 0.0, beta2 = 0.9;
  int batch_size = 32;
};

// sinusoid -> Linear -> Mish -> Linear, over the raw timestep (no gradient reaches the timestep).
template <class T>
class TimeEmbedding {
 public:
  TimeEmbedding() = default;
  TimeEmbedding(int dim, int hidden, const std::string& name);
  void init(Rng& rng);
  void forward(const std::vector<double>& t, nn::Matrix<T>& e);
  void backward(const nn::Matrix<T>& de);  // accumulates the weights' gradients
  nn::ParamList<T> params();

 private:
  nn::SinusoidalPosEmb pos_;
  nn::Linear<T> l1_, l2_;
  nn::Mish mish_;
  nn::Matrix<T> p_, a_, h_, dh_, da_;
};

// The input of either network: [x, one-hot of task, time embedding (when time-conditioned)].
template <class T>
void conditioned_input(const nn::Matrix<T>& x, const std::vector<int>& task, int num_tasks,
                       const nn::Matrix<T>* time, nn::Matrix<T>& in);

template <class T>
class Critic {
 public:
  Critic(const GanConfig& cfg, Rng& rng);
  // d = D(x | task, t): x is batch x state_dim, task and t one per row (t ignored unless time-conditioned).
  void forward(const nn::Matrix<T>& x, const std::vector<int>& task, const std::vector<double>& t,
               nn::Matrix<T>& d);
  // After forward: accumulates the gradients of sum_b dd_b D_b into the weights; writes dD/dx to dx
  // (when non-null).
  void backward(const nn::Matrix<T>& dd, nn::Matrix<T>* dx);
  // lambda mean_b (|dD/dx_b| - 1)^2 at x (its own forward), with its weight gradient accumulated.
  T gradient_penalty(const nn::Matrix<T>& x, const std::vector<int>& task, const std::vector<double>& t,
                     double lambda);
  nn::ParamList<T> params();

 private:
  GanConfig cfg_;
  std::vector<nn::Linear<T>> layers_;  // hidden layers, then the output
  TimeEmbedding<T> time_;
  nn::Matrix<T> e_, in_;
  std::vector<nn::Matrix<T>> a_, h_;  // per hidden layer: pre-activation, activation
  nn::Matrix<T> dd_tmp_, dh_, da_;
};

template <class T>
class Generator {
 public:
  Generator(const GanConfig& cfg, Rng& rng);
  // x = G(z | task, t): z is batch x noise_dim. In training mode BatchNorm uses (and tracks) the batch's
  // statistics; in eval mode its running ones (replay samples in eval mode: each state depends on its
  // own noise alone).
  void forward(const nn::Matrix<T>& z, const std::vector<int>& task, const std::vector<double>& t,
               nn::Matrix<T>& x);
  void backward(const nn::Matrix<T>& dx);  // after forward: accumulates the weights' gradients
  void train(bool on);
  nn::ParamList<T> params();
  // BatchNorm running statistics, for checkpoints: (name, matrix) pairs.
  std::vector<std::pair<std::string, nn::Matrix<T>*>> buffers();

 private:
  GanConfig cfg_;
  std::vector<nn::Linear<T>> layers_;      // hidden layers, then the output
  std::vector<nn::BatchNorm1d<T>> norms_;  // for hidden layers 1 .. n-1
  nn::LeakyReLU act_;
  TimeEmbedding<T> time_;
  nn::Matrix<T> e_, in_, out_;
  std::vector<nn::Matrix<T>> a_, n_, h_;          // per hidden layer: linear output, normalised, activation
  nn::Matrix<T> bx_, bdout_, bdh_, bdpre_, bda_;  // backward's, kept so that a step allocates nothing new
};

// The trained pair over single states (windows of H = 1), with both optimisers, the longest real
// trajectory of every task it has seen (t-DGR replays timesteps 0 .. L - 1), and the step count.
class StateGan {
 public:
  StateGan(const GanConfig& cfg, std::uint64_t seed);

  bool time_conditioned() const { return cfg_.time_conditioned; }
  long long critic_steps() const { return critic_opt_.steps(); }
  long long num_params();  // the generator's

  void record_real(const Dataset& ds, const std::vector<int>& trajectories);
  int max_length(int task) const { return max_length_[static_cast<size_t>(task)]; }
  std::vector<int> seen_tasks() const;

  // `steps` critic steps on minibatches of `data` (H = 1 windows), the generator stepped every
  // critic_steps of them; on_progress(done, steps, mean critic loss since the last call).
  double train(const WindowSet& data, long steps, std::uint64_t seed,
               const std::function<void(long, long, double)>& on_progress, long report_every = 500);
  // One state per (task, start); starts are ignored without time conditioning.
  WindowSet sample(const std::vector<int>& tasks, const std::vector<double>& starts, std::uint64_t seed);

  // For checkpoints: `name` (the generator, its Adam state, BatchNorm statistics and lengths) and
  // `name`/critic (the critic and its Adam state).
  std::vector<ModelState> save_state(const std::string& name);
  void load_state(const std::vector<ModelState>& models, const std::string& name, const std::string& source);

 private:
  GanConfig cfg_;
  Rng init_rng_;
  Generator<float> gen_;
  Critic<float> critic_;
  nn::Adam<float> gen_opt_, critic_opt_;
  std::vector<int> max_length_;
};

}  // namespace tdgr::gan
