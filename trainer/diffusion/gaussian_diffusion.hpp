#pragma once
// The Gaussian diffusion process of t-DGR (Ho et al. 2020, as in Janner's Diffuser and the t-DGR code):
// a cosine noise schedule, epsilon prediction, an L1 (default) or L2 training loss, and two samplers,
// full ancestral DDPM and DDIM with K evenly spaced steps. Single precision, like the reference.
//
// Schedule (computed in double, stored as float): T steps, s = 0.008,
//   abar(k) = cos^2(((k / T) + s) / (1 + s) * pi / 2) / cos^2(s / (1 + s) * pi / 2),  k = 0 .. T
//   beta_t  = clip(1 - abar(t + 1) / abar(t), 0, max_beta),  t = 0 .. T-1   (max_beta = 0.9999)
// and from the clipped betas: alpha_t = 1 - beta_t, alphas_cumprod[t] = prod_{j <= t} alpha_j,
// alphas_cumprod_prev[t] = alphas_cumprod[t-1] (1 at t = 0), and the posterior q(x_{t-1} | x_t, x0):
//   mean = coef1[t] x0 + coef2[t] x_t,  coef1 = beta_t sqrt(abar_prev) / (1 - abar_t),
//   coef2 = (1 - abar_prev) sqrt(alpha_t) / (1 - abar_t),
//   variance = beta_t (1 - abar_prev) / (1 - abar_t),  log-variance clipped below at 1e-20.
//
// Conditioning (task one-hot `cond`, trajectory timestep `traj_t`) is passed to the network untouched:
// only the data is noised. Sampling is batched over many samples and split over threads; each sample's
// noise comes from its own stream Rng(derive_seed(seed, sample index)), and samples are processed in
// fixed chunks of SampleOptions::chunk consecutive indices, so the result is bitwise independent of the
// thread count (and of which thread runs which chunk).
//
// Normalisation: the reference uses none (its states already lie in about [-1, 1], which matters
// because x0 is clamped to [-1, 1] while sampling). An optional per-dimension min-max normaliser to
// [-1, 1] can be fitted and stored with the model (Normalizer::to_json / from_json); it is off by
// default. When on, training and average_loss() encode x0 and the samplers decode their output.
#include <cstdint>
#include <string>
#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/choices.hpp"
#include "trainer/diffusion/denoiser.hpp"
#include "trainer/json.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/tensor.hpp"

namespace tdgr::diffusion {

using MatF = nn::Matrix<float>;

// Standard normal numbers by the Box-Muller transform from an Rng; the second value of each pair is
// kept for the next call.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed = 0) : rng_(seed) {}
  double next();
  void fill(MatF& m);  // every element, in storage order
  Rng& rng() { return rng_; }

 private:
  Rng rng_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// Per-dimension affine map x_n = x * scale + offset; fit() takes each dimension's [min, max] to
// [-1, 1] (a constant dimension maps to 0). Disabled (identity) unless fitted or enabled by hand.
struct Normalizer {
  bool enabled = false;
  std::vector<double> scale, offset;

  static Normalizer fit(const MatF& data);  // rows: samples
  void encode(MatF& x) const;               // in place; no-op when disabled
  void decode(MatF& x) const;
  json::Value to_json() const;
  static Normalizer from_json(const json::Value& v);
};

enum class LossType { L1, L2 };

// What the network predicts: the noise (the reference, DDPM's epsilon) or the clean sample x0 (Diffuser's
// predict_epsilon=False). With x0 the net need not pass the noise through itself: predicting epsilon for
// 39 x 16 windows asks a U-net to carry a 624-wide identity map through its narrowest layer, which a
// 32-wide CPU-sized U-net cannot (measured: its samples stay noise); x0 prediction learns the windows'
// low-dimensional structure directly. Samplers derive epsilon from x0 where they need it.
// V is Salimans & Ho's v = sqrt(abar) eps - sqrt(1 - abar) x0: x0-like at high noise, epsilon-like at low
// noise, so neither end of the schedule asks the net for a map it cannot carry.
using tdgr::Prediction;  // { Epsilon, X0, V }, named in trainer/choices.hpp

struct DiffusionConfig {
  int timesteps = 1000;
  double cosine_s = 0.008;
  double max_beta = 0.9999;
  LossType loss = LossType::L1;
  bool clip_denoised = true;  // clamp the x0 estimate to [-clip_range, clip_range] at every sampling step
  double clip_range = 1.0;    // 1 for data in [-1, 1] (the reference); wider for standardised windows
  Prediction prediction = Prediction::Epsilon;
};

using tdgr::Sampler;  // { DDPM, DDIM }, named in trainer/choices.hpp

struct SampleOptions {
  Sampler sampler = Sampler::DDPM;
  int ddim_steps = 50;  // K, DDIM only
  double ddim_eta = 0;  // DDIM only; 0 = deterministic given x_T
  int threads = 1;      // the caller's denoiser runs on one thread, clones on the others
  int chunk = 256;      // samples per network call; fixes the split, so results depend on it only
                        // through float rounding of the matrix products, never on `threads`
  std::uint64_t seed = 0;
};

struct SampleResult {
  MatF x;                    // n x data_dim (decoded if the normaliser is on)
  int evals_per_sample = 0;  // network evaluations per sample: T for DDPM, K for DDIM
};

// A clone of a net that trains one shard of a batch (GaussianDiffusion::train_step_sharded), with its
// parameter list kept (building it allocates).
struct ShardReplica {
  std::unique_ptr<Denoiser<float>> net;
  nn::ParamList<float> params;
  explicit ShardReplica(const Denoiser<float>& of) : net(of.clone()), params(net->params()) {}
};

class GaussianDiffusion {
 public:
  explicit GaussianDiffusion(DiffusionConfig cfg = {});

  const DiffusionConfig& config() const { return cfg_; }
  int timesteps() const { return cfg_.timesteps; }

  // The schedule, each of length T (float, as stored).
  const std::vector<float>& betas() const { return betas_; }
  const std::vector<float>& alphas_cumprod() const { return alphas_cumprod_; }
  const std::vector<float>& alphas_cumprod_prev() const { return alphas_cumprod_prev_; }
  const std::vector<float>& posterior_variance() const { return posterior_variance_; }
  const std::vector<float>& posterior_log_variance_clipped() const { return posterior_log_variance_clipped_; }
  const std::vector<float>& posterior_mean_coef1() const { return posterior_mean_coef1_; }
  const std::vector<float>& posterior_mean_coef2() const { return posterior_mean_coef2_; }
  // abar(k) before clipping, k = 0 .. T (double), for tests.
  static std::vector<double> cosine_alphas_cumprod(int timesteps, double s);

  Normalizer& normalizer() { return normalizer_; }
  const Normalizer& normalizer() const { return normalizer_; }
  void set_normalizer(Normalizer n) { normalizer_ = std::move(n); }

  // x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise, row i at step t[i] (x0 already normalised).
  void q_sample(const MatF& x0, const std::vector<double>& t, const MatF& noise, MatF& xt) const;

  // One training step: t ~ U{0..T-1} and noise ~ N(0, I) per sample from rng, the loss of the
  // predicted noise, backward, and Adam (opt: the net's, whose parameter list is the one zeroed). cond
  // (B x cond_dim) and traj_t (B) may be null when the
  // denoiser does not use them. Runs on the calling thread's active team (thread_team.hpp), if any, with
  // the same results. Returns the loss (before the step).
  float train_step(Denoiser<float>& net, nn::Adam<float>& opt, const MatF& x0, const MatF* cond,
                   const std::vector<double>* traj_t, Rng& rng);
  // The same step with the batch cut into replicas.size() + 1 shards of consecutive rows (at most the
  // batch size): shard 0 on net itself, shard s on replicas[s - 1] (of net, brought to its weights
  // first); the shards run as parts of `team` (nullptr: one after another). t and the noise are drawn
  // for the whole batch as train_step draws them, each shard's gradient is scaled to the batch mean, and
  // the others' gradients are added to net's in shard order before Adam (on `team`): the result depends
  // on the number of shards, never on the number of threads, and one shard is train_step. Each shard is
  // a whole forward and backward pass, so two cores gain on a net whose products are too small to split
  // (the default's small U-net). Returns the batch loss.
  float train_step_sharded(Denoiser<float>& net, std::vector<ShardReplica>& replicas, nn::Adam<float>& opt,
                           const MatF& x0, const MatF* cond, const std::vector<double>* traj_t, Rng& rng,
                           ThreadTeam* team);
  // The same without zeroing or stepping: accumulates grad_scale * d(loss) into the parameter
  // gradients (for gradient accumulation). Returns the loss.
  float accumulate_gradients(Denoiser<float>& net, const MatF& x0, const MatF* cond,
                             const std::vector<double>* traj_t, Rng& rng, float grad_scale = 1);

  // The training loss averaged over held data (one t and noise draw per sample and repeat, all from
  // `seed`, so the value is reproducible); evaluated in chunks of 256, no gradients.
  // average_loss and sample only read `net`: they run on clones of it, freed on return, so no call leaves
  // its activations in the net (a run's memory between and during stages does not depend on the last
  // sampling's size).
  double average_loss(const Denoiser<float>& net, const MatF& data, const MatF* cond,
                      const std::vector<double>* traj_t, std::uint64_t seed, int repeats = 1) const;

  // n samples; cond (n x cond_dim) and traj_t (n) may be null when the denoiser does not use them.
  SampleResult sample(const Denoiser<float>& net, int n, const MatF* cond, const std::vector<double>* traj_t,
                      const SampleOptions& opt) const;

  // The DDIM timesteps for K steps, descending: round(linspace(T-1, 0, K)), distinct.
  std::vector<int> ddim_timesteps(int k) const;

  json::Value to_json() const;  // config + normaliser
  static GaussianDiffusion from_json(const json::Value& v);

 private:
  float loss_and_grad(const MatF& pred, const MatF& target, MatF* grad) const;
  // What the net is trained to output for clean x0, noise and steps t (per row).
  void target_for(const MatF& x0, const MatF& noise, const std::vector<double>& t, MatF& target) const;
  // A training batch's draws from rng, in train_step's order: x0n_ (x0 normalised), t_, noise_ and the
  // noised xt_.
  void draw_noised_batch(const MatF& x0, Rng& rng);
  void sample_chunk(Denoiser<float>& net, int begin, int end, const MatF* cond,
                    const std::vector<double>* traj_t, const SampleOptions& opt, MatF& out) const;

  DiffusionConfig cfg_;
  Normalizer normalizer_;
  std::vector<float> betas_, alphas_cumprod_, alphas_cumprod_prev_, sqrt_alphas_cumprod_,
      sqrt_one_minus_alphas_cumprod_, sqrt_recip_alphas_cumprod_, sqrt_recipm1_alphas_cumprod_,
      posterior_variance_, posterior_log_variance_clipped_, posterior_mean_coef1_, posterior_mean_coef2_;
  // Training buffers, reused between steps.
  MatF x0n_, noise_, xt_, eps_, d_eps_, target_;
  std::vector<double> t_;
  // Each shard's rows and results (train_step_sharded).
  struct Shard {
    MatF xt, cond, eps, target, d_eps;
    std::vector<double> t, traj_t;
    float loss = 0;
  };
  std::vector<Shard> shards_;
};

const char* loss_name(LossType l);

}  // namespace tdgr::diffusion
