#include "trainer/diffusion/gaussian_diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "trainer/nn/losses.hpp"
#include "trainer/parallel.hpp"

namespace tdgr::diffusion {

// ---------------------------------------------------------------------------------------------------
// NormalStream

double NormalStream::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  double u1 = rng_.uniform();
  while (u1 <= 0) u1 = rng_.uniform();  // log(0) guard; uniform() is in [0, 1)
  const double u2 = rng_.uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

void NormalStream::fill(MatF& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(next());
}

// ---------------------------------------------------------------------------------------------------
// Normalizer

Normalizer Normalizer::fit(const MatF& data) {
  if (data.rows() == 0) throw std::invalid_argument("Normalizer::fit: no data");
  Normalizer n;
  n.enabled = true;
  const Eigen::Index d = data.cols();
  n.scale.resize(static_cast<size_t>(d));
  n.offset.resize(static_cast<size_t>(d));
  for (Eigen::Index j = 0; j < d; ++j) {
    const double lo = data.col(j).minCoeff(), hi = data.col(j).maxCoeff();
    const size_t k = static_cast<size_t>(j);
    if (hi > lo) {
      n.scale[k] = 2.0 / (hi - lo);
      n.offset[k] = -1.0 - lo * n.scale[k];
    } else {
      n.scale[k] = 1.0;
      n.offset[k] = -lo;
    }
  }
  return n;
}

void Normalizer::encode(MatF& x) const {
  if (!enabled) return;
  if (static_cast<size_t>(x.cols()) != scale.size())
    throw std::invalid_argument("Normalizer: dimension mismatch");
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const float a = static_cast<float>(scale[static_cast<size_t>(j)]);
    const float b = static_cast<float>(offset[static_cast<size_t>(j)]);
    x.col(j).array() = x.col(j).array() * a + b;
  }
}

void Normalizer::decode(MatF& x) const {
  if (!enabled) return;
  if (static_cast<size_t>(x.cols()) != scale.size())
    throw std::invalid_argument("Normalizer: dimension mismatch");
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    const double a = scale[static_cast<size_t>(j)], b = offset[static_cast<size_t>(j)];
    x.col(j).array() = (x.col(j).array() - static_cast<float>(b)) * static_cast<float>(1.0 / a);
  }
}

json::Value Normalizer::to_json() const {
  json::Value v = json::Value::object({{"enabled", enabled}});
  v.set("scale", json::Value(scale));
  v.set("offset", json::Value(offset));
  return v;
}

Normalizer Normalizer::from_json(const json::Value& v) {
  Normalizer n;
  n.enabled = v.at("enabled").as_bool();
  for (const json::Value& e : v.at("scale").as_array()) n.scale.push_back(e.as_double());
  for (const json::Value& e : v.at("offset").as_array()) n.offset.push_back(e.as_double());
  if (n.scale.size() != n.offset.size())
    throw std::runtime_error(v.where() + ": scale and offset differ in length");
  return n;
}

// ---------------------------------------------------------------------------------------------------
// Schedule

const char* loss_name(LossType l) { return l == LossType::L1 ? "l1" : "l2"; }
std::vector<double> GaussianDiffusion::cosine_alphas_cumprod(int timesteps, double s) {
  const double pi = 3.14159265358979323846;
  std::vector<double> ac(static_cast<size_t>(timesteps) + 1);
  for (int k = 0; k <= timesteps; ++k) {
    const double c = std::cos(((static_cast<double>(k) / timesteps) + s) / (1 + s) * pi * 0.5);
    ac[static_cast<size_t>(k)] = c * c;
  }
  const double a0 = ac[0];
  for (double& a : ac) a /= a0;
  return ac;
}

GaussianDiffusion::GaussianDiffusion(DiffusionConfig cfg) : cfg_(cfg) {
  if (cfg_.timesteps < 1) throw std::invalid_argument("GaussianDiffusion: timesteps must be >= 1");
  const int T = cfg_.timesteps;
  const std::vector<double> abar = cosine_alphas_cumprod(T, cfg_.cosine_s);
  auto resize = [T](std::vector<float>& v) { v.assign(static_cast<size_t>(T), 0.f); };
  for (auto* v : {&betas_, &alphas_cumprod_, &alphas_cumprod_prev_, &sqrt_alphas_cumprod_,
                  &sqrt_one_minus_alphas_cumprod_, &sqrt_recip_alphas_cumprod_, &sqrt_recipm1_alphas_cumprod_,
                  &posterior_variance_, &posterior_log_variance_clipped_, &posterior_mean_coef1_,
                  &posterior_mean_coef2_})
    resize(*v);
  double prod = 1.0;
  for (int t = 0; t < T; ++t) {
    const size_t i = static_cast<size_t>(t);
    const double beta = std::clamp(1.0 - abar[i + 1] / abar[i], 0.0, cfg_.max_beta);
    const double alpha = 1.0 - beta;
    const double prev = prod;
    prod *= alpha;
    const double post_var = beta * (1.0 - prev) / (1.0 - prod);
    betas_[i] = static_cast<float>(beta);
    alphas_cumprod_[i] = static_cast<float>(prod);
    alphas_cumprod_prev_[i] = static_cast<float>(prev);
    sqrt_alphas_cumprod_[i] = static_cast<float>(std::sqrt(prod));
    sqrt_one_minus_alphas_cumprod_[i] = static_cast<float>(std::sqrt(1.0 - prod));
    sqrt_recip_alphas_cumprod_[i] = static_cast<float>(std::sqrt(1.0 / prod));
    sqrt_recipm1_alphas_cumprod_[i] = static_cast<float>(std::sqrt(1.0 / prod - 1.0));
    posterior_variance_[i] = static_cast<float>(post_var);
    posterior_log_variance_clipped_[i] = static_cast<float>(std::log(std::max(post_var, 1e-20)));
    posterior_mean_coef1_[i] = static_cast<float>(beta * std::sqrt(prev) / (1.0 - prod));
    posterior_mean_coef2_[i] = static_cast<float>((1.0 - prev) * std::sqrt(alpha) / (1.0 - prod));
  }
}

std::vector<int> GaussianDiffusion::ddim_timesteps(int k) const {
  const int T = cfg_.timesteps;
  if (k < 1 || k > T) throw std::invalid_argument("DDIM: steps must be in 1.." + std::to_string(T));
  std::vector<int> seq;
  for (int i = 0; i < k; ++i) {
    const double v = k == 1 ? T - 1 : (T - 1) * (1.0 - static_cast<double>(i) / (k - 1));
    const int t = static_cast<int>(std::lround(v));
    if (seq.empty() || t < seq.back()) seq.push_back(t);
  }
  return seq;
}

// ---------------------------------------------------------------------------------------------------
// Training

void GaussianDiffusion::q_sample(const MatF& x0, const std::vector<double>& t, const MatF& noise,
                                 MatF& xt) const {
  if (noise.rows() != x0.rows() || noise.cols() != x0.cols() ||
      static_cast<Eigen::Index>(t.size()) != x0.rows())
    throw std::invalid_argument("q_sample: shape mismatch");
  nn::ensure_shape(xt, x0.rows(), x0.cols());
  for (Eigen::Index b = 0; b < x0.rows(); ++b) {
    const size_t k = static_cast<size_t>(t[static_cast<size_t>(b)]);
    xt.row(b) = sqrt_alphas_cumprod_[k] * x0.row(b) + sqrt_one_minus_alphas_cumprod_[k] * noise.row(b);
  }
}

void GaussianDiffusion::target_for(const MatF& x0, const MatF& noise, const std::vector<double>& t,
                                   MatF& target) const {
  switch (cfg_.prediction) {
    case Prediction::Epsilon:
      target = noise;
      return;
    case Prediction::X0:
      target = x0;
      return;
    case Prediction::V:
      nn::ensure_shape(target, x0.rows(), x0.cols());
      for (Eigen::Index b = 0; b < x0.rows(); ++b) {
        const size_t k = static_cast<size_t>(t[static_cast<size_t>(b)]);
        target.row(b) =
            sqrt_alphas_cumprod_[k] * noise.row(b) - sqrt_one_minus_alphas_cumprod_[k] * x0.row(b);
      }
      return;
  }
}

float GaussianDiffusion::loss_and_grad(const MatF& pred, const MatF& target, MatF* grad) const {
  return cfg_.loss == LossType::L1 ? nn::l1_loss(pred, target, grad) : nn::mse_loss(pred, target, grad);
}

namespace {
void check_inputs(const Denoiser<float>& net, const MatF& x0, const MatF* cond,
                  const std::vector<double>* traj_t, const char* where) {
  const std::string w = where;
  if (x0.cols() != net.data_dim())
    throw std::invalid_argument(w + ": data has " + std::to_string(x0.cols()) +
                                " columns, the denoiser expects " + std::to_string(net.data_dim()));
  if (net.cond_dim() > 0 && (!cond || cond->rows() != x0.rows() || cond->cols() != net.cond_dim()))
    throw std::invalid_argument(w + ": the denoiser needs a " + std::to_string(net.cond_dim()) +
                                "-column cond with one row per sample");
  if (net.uses_traj_time() && (!traj_t || static_cast<Eigen::Index>(traj_t->size()) != x0.rows()))
    throw std::invalid_argument(w + ": the denoiser needs one trajectory timestep per sample");
}
}  // namespace

void GaussianDiffusion::draw_noised_batch(const MatF& x0, Rng& rng) {
  x0n_ = x0;
  normalizer_.encode(x0n_);
  t_.resize(static_cast<size_t>(x0.rows()));
  const int T = cfg_.timesteps;
  for (double& t : t_) t = static_cast<double>(std::min(T - 1, static_cast<int>(rng.uniform() * T)));
  NormalStream normal(rng.next_u64());
  nn::ensure_shape(noise_, x0.rows(), x0.cols());
  normal.fill(noise_);
  q_sample(x0n_, t_, noise_, xt_);
}

float GaussianDiffusion::accumulate_gradients(Denoiser<float>& net, const MatF& x0, const MatF* cond,
                                              const std::vector<double>* traj_t, Rng& rng, float grad_scale) {
  check_inputs(net, x0, cond, traj_t, "train_step");
  draw_noised_batch(x0, rng);
  DenoiserInput<float> in;
  in.x = &xt_;
  in.t = &t_;
  in.traj_t = net.uses_traj_time() ? traj_t : nullptr;
  in.cond = net.cond_dim() > 0 ? cond : nullptr;
  net.forward(in, eps_);
  target_for(x0n_, noise_, t_, target_);
  const float loss = loss_and_grad(eps_, target_, &d_eps_);
  if (grad_scale != 1.f) d_eps_ *= grad_scale;
  net.backward(d_eps_);
  return loss;
}

float GaussianDiffusion::train_step(Denoiser<float>& net, nn::Adam<float>& opt, const MatF& x0,
                                    const MatF* cond, const std::vector<double>* traj_t, Rng& rng) {
  nn::zero_grads(opt.params());  // the net's list, kept by Adam (building it allocates)
  const float loss = accumulate_gradients(net, x0, cond, traj_t, rng, 1.f);
  opt.step(active_team());
  return loss;
}

float GaussianDiffusion::train_step_sharded(Denoiser<float>& net, std::vector<ShardReplica>& replicas,
                                            nn::Adam<float>& opt, const MatF& x0, const MatF* cond,
                                            const std::vector<double>* traj_t, Rng& rng, ThreadTeam* team) {
  check_inputs(net, x0, cond, traj_t, "train_step_sharded");
  const Eigen::Index B = x0.rows();
  const int S = static_cast<int>(replicas.size()) + 1;
  if (S > B)
    throw std::invalid_argument("train_step_sharded: " + std::to_string(S) + " shards of a batch of " +
                                std::to_string(B) + " (expected at most the batch size)");
  draw_noised_batch(x0, rng);  // the whole batch's, in train_step's order
  target_for(x0n_, noise_, t_, target_);
  const nn::ParamList<float>& master = opt.params();  // kept lists: building one allocates
  shards_.resize(static_cast<size_t>(S));
  const auto run_shard = [&](int s) {
    Shard& w = shards_[static_cast<size_t>(s)];
    // shard 0 on the net itself, the others on replicas brought to its weights (each by its own worker)
    Denoiser<float>& rep = s == 0 ? net : *replicas[static_cast<size_t>(s - 1)].net;
    const nn::ParamList<float>& own = s == 0 ? master : replicas[static_cast<size_t>(s - 1)].params;
    if (s > 0)
      for (size_t i = 0; i < own.size(); ++i) own[i]->value = master[i]->value;
    nn::zero_grads(own);
    const Eigen::Index r0 = s * B / S, rows = (s + 1) * B / S - r0;
    w.xt = xt_.middleRows(r0, rows);
    w.target = target_.middleRows(r0, rows);
    w.t.assign(t_.begin() + r0, t_.begin() + r0 + rows);
    DenoiserInput<float> in;
    in.x = &w.xt;
    in.t = &w.t;
    if (net.uses_traj_time()) {
      w.traj_t.assign(traj_t->begin() + r0, traj_t->begin() + r0 + rows);
      in.traj_t = &w.traj_t;
    }
    if (net.cond_dim() > 0) {
      w.cond = cond->middleRows(r0, rows);
      in.cond = &w.cond;
    }
    rep.forward(in, w.eps);
    // the shard's mean loss and its gradient, as shares of the batch's mean
    const float share = static_cast<float>(rows) / static_cast<float>(B);
    w.loss = loss_and_grad(w.eps, w.target, &w.d_eps) * share;
    w.d_eps *= share;
    rep.backward(w.d_eps);
  };
  if (team && team->active() > 1)
    team->run(S, run_shard);
  else
    for (int s = 0; s < S; ++s) run_shard(s);
  // The net's gradient (shard 0's) plus the others', in shard order: each tensor summed by one worker,
  // the same sum on any thread count.
  const auto sum_part = [&](int part, int parts) {
    for (size_t i = static_cast<size_t>(part); i < master.size(); i += static_cast<size_t>(parts))
      for (const ShardReplica& r : replicas) master[i]->grad += r.params[i]->grad;
  };
  if (team && team->active() > 1) {
    const int parts = team->active();
    team->run(parts, [&](int part) { sum_part(part, parts); });
  } else {
    sum_part(0, 1);
  }
  float loss = 0;
  for (const Shard& w : shards_) loss += w.loss;
  opt.step(team);
  return loss;
}

double GaussianDiffusion::average_loss(const Denoiser<float>& model, const MatF& data, const MatF* cond,
                                       const std::vector<double>* traj_t, std::uint64_t seed,
                                       int repeats) const {
  check_inputs(model, data, cond, traj_t, "average_loss");
  if (data.rows() == 0 || repeats < 1) return 0.0;
  const std::unique_ptr<Denoiser<float>> work = model.clone();
  Denoiser<float>& net = *work;
  const Eigen::Index n = data.rows(), D = data.cols(), chunk = 256;
  NormalStream normal(seed);
  MatF x0, noise, xt, eps, cchunk, target;
  std::vector<double> t, tt;
  double total = 0;
  for (int r = 0; r < repeats; ++r) {
    for (Eigen::Index b0 = 0; b0 < n; b0 += chunk) {
      const Eigen::Index m = std::min(chunk, n - b0);
      x0 = data.middleRows(b0, m);
      normalizer_.encode(x0);
      t.resize(static_cast<size_t>(m));
      for (double& v : t)
        v = static_cast<double>(
            std::min(cfg_.timesteps - 1, static_cast<int>(normal.rng().uniform() * cfg_.timesteps)));
      nn::ensure_shape(noise, m, D);
      normal.fill(noise);
      q_sample(x0, t, noise, xt);
      DenoiserInput<float> in;
      in.x = &xt;
      in.t = &t;
      if (net.cond_dim() > 0) {
        cchunk = cond->middleRows(b0, m);
        in.cond = &cchunk;
      }
      if (net.uses_traj_time()) {
        tt.assign(traj_t->begin() + b0, traj_t->begin() + b0 + m);
        in.traj_t = &tt;
      }
      net.forward(in, eps);
      target_for(x0, noise, t, target);
      total += static_cast<double>(loss_and_grad(eps, target, nullptr)) * static_cast<double>(m);
    }
  }
  return total / (static_cast<double>(n) * repeats);
}

// ---------------------------------------------------------------------------------------------------
// Sampling

void GaussianDiffusion::sample_chunk(Denoiser<float>& net, int begin, int end, const MatF* cond,
                                     const std::vector<double>* traj_t, const SampleOptions& opt,
                                     MatF& out) const {
  const int m = end - begin, D = net.data_dim();
  std::vector<NormalStream> streams;
  streams.reserve(static_cast<size_t>(m));
  for (int i = begin; i < end; ++i)
    streams.emplace_back(derive_seed(opt.seed, static_cast<std::uint64_t>(i)));
  auto draw = [&](MatF& z) {
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < D; ++j) z(r, j) = static_cast<float>(streams[static_cast<size_t>(r)].next());
  };

  MatF x(m, D), z(m, D), eps, x0(m, D), cchunk;
  std::vector<double> t(static_cast<size_t>(m)), tt;
  draw(x);  // x_T ~ N(0, I)
  DenoiserInput<float> in;
  in.x = &x;
  in.t = &t;
  if (net.cond_dim() > 0) {
    cchunk = cond->middleRows(begin, m);
    in.cond = &cchunk;
  }
  if (net.uses_traj_time()) {
    tt.assign(traj_t->begin() + begin, traj_t->begin() + end);
    in.traj_t = &tt;
  }
  const bool clip = cfg_.clip_denoised;
  const float bound = static_cast<float>(cfg_.clip_range);
  auto clamp_x0 = [&] {
    if (clip) x0 = x0.cwiseMax(-bound).cwiseMin(bound);
  };
  // x0 from the net's output at step k (its target: epsilon, x0 or v).
  auto estimate_x0 = [&](size_t k) {
    switch (cfg_.prediction) {
      case Prediction::X0:
        x0 = eps;
        break;
      case Prediction::Epsilon:
        x0 = sqrt_recip_alphas_cumprod_[k] * x - sqrt_recipm1_alphas_cumprod_[k] * eps;
        break;
      case Prediction::V:
        x0 = sqrt_alphas_cumprod_[k] * x - sqrt_one_minus_alphas_cumprod_[k] * eps;
        break;
    }
  };

  if (opt.sampler == Sampler::DDPM) {
    for (int step = cfg_.timesteps - 1; step >= 0; --step) {
      const size_t k = static_cast<size_t>(step);
      std::fill(t.begin(), t.end(), static_cast<double>(step));
      net.forward(in, eps);
      estimate_x0(k);
      clamp_x0();
      // x <- posterior mean (+ noise for t > 0); x0 and x are read before x is written, element-wise.
      x = posterior_mean_coef1_[k] * x0 + posterior_mean_coef2_[k] * x;
      if (step > 0) {
        draw(z);
        x += std::exp(0.5f * posterior_log_variance_clipped_[k]) * z;
      }
    }
  } else {
    const std::vector<int> seq = ddim_timesteps(opt.ddim_steps);
    for (size_t s = 0; s < seq.size(); ++s) {
      const size_t k = static_cast<size_t>(seq[s]);
      std::fill(t.begin(), t.end(), static_cast<double>(seq[s]));
      net.forward(in, eps);
      const double ab = alphas_cumprod_[k];
      const double ab_prev = s + 1 < seq.size() ? alphas_cumprod_[static_cast<size_t>(seq[s + 1])] : 1.0;
      estimate_x0(k);
      if (clip || cfg_.prediction != Prediction::Epsilon) {
        clamp_x0();
        // Re-derive the noise from the clamped x0 so the update stays on the x0 it predicts.
        eps = (x - static_cast<float>(std::sqrt(ab)) * x0) * static_cast<float>(1.0 / std::sqrt(1.0 - ab));
      }
      const double sigma =
          opt.ddim_eta * std::sqrt(std::max(0.0, (1 - ab_prev) / (1 - ab) * (1 - ab / ab_prev)));
      const double c = std::sqrt(std::max(0.0, 1 - ab_prev - sigma * sigma));
      x = static_cast<float>(std::sqrt(ab_prev)) * x0 + static_cast<float>(c) * eps;
      if (sigma > 0) {
        draw(z);
        x += static_cast<float>(sigma) * z;
      }
    }
  }
  out.middleRows(begin, m) = x;
}

SampleResult GaussianDiffusion::sample(const Denoiser<float>& net, int n, const MatF* cond,
                                       const std::vector<double>* traj_t, const SampleOptions& opt) const {
  if (n < 0) throw std::invalid_argument("sample: negative sample count");
  if (net.cond_dim() > 0 && (!cond || cond->rows() != n || cond->cols() != net.cond_dim()))
    throw std::invalid_argument("sample: the denoiser needs a " + std::to_string(net.cond_dim()) +
                                "-column cond with one row per sample");
  if (net.uses_traj_time() && (!traj_t || static_cast<int>(traj_t->size()) != n))
    throw std::invalid_argument("sample: the denoiser needs one trajectory timestep per sample");
  if (opt.chunk < 1) throw std::invalid_argument("sample: chunk must be >= 1");
  SampleResult res;
  res.evals_per_sample =
      opt.sampler == Sampler::DDPM ? cfg_.timesteps : static_cast<int>(ddim_timesteps(opt.ddim_steps).size());
  res.x.resize(n, net.data_dim());
  const int chunks = (n + opt.chunk - 1) / opt.chunk;
  const int threads = std::max(1, std::min(opt.threads, chunks));
  std::vector<std::unique_ptr<Denoiser<float>>> clones;  // a denoiser per worker: its buffers are its own
  for (int i = 0; i < threads; ++i) clones.push_back(net.clone());
  parallel_for(static_cast<size_t>(chunks), threads, [&](size_t c, int w) {
    Denoiser<float>& d = *clones[static_cast<size_t>(w)];
    const int begin = static_cast<int>(c) * opt.chunk;
    sample_chunk(d, begin, std::min(n, begin + opt.chunk), cond, traj_t, opt, res.x);
  });
  normalizer_.decode(res.x);
  return res;
}

// ---------------------------------------------------------------------------------------------------
// Storage

json::Value GaussianDiffusion::to_json() const {
  json::Value v = json::Value::object({{"timesteps", cfg_.timesteps},
                                       {"cosine_s", cfg_.cosine_s},
                                       {"max_beta", cfg_.max_beta},
                                       {"loss", loss_name(cfg_.loss)},
                                       {"clip_denoised", cfg_.clip_denoised},
                                       {"clip_range", cfg_.clip_range},
                                       {"prediction", choice_name(cfg_.prediction)}});
  v.set("normalizer", normalizer_.to_json());
  return v;
}

GaussianDiffusion GaussianDiffusion::from_json(const json::Value& v) {
  DiffusionConfig cfg;
  cfg.timesteps = static_cast<int>(v.at("timesteps").as_int());
  cfg.cosine_s = v.at("cosine_s").as_double();
  cfg.max_beta = v.at("max_beta").as_double();
  const std::string& loss = v.at("loss").as_string();
  if (loss != "l1" && loss != "l2")
    throw std::runtime_error(v.at("loss").where() + ": expected \"l1\" or \"l2\"");
  cfg.loss = loss == "l1" ? LossType::L1 : LossType::L2;
  cfg.clip_denoised = v.at("clip_denoised").as_bool();
  if (v.contains("clip_range")) cfg.clip_range = v.at("clip_range").as_double();
  if (v.contains("prediction")) {
    const json::Value& p = v.at("prediction");
    try {
      cfg.prediction = parse_choice<Prediction>(p.as_string());
    } catch (const std::runtime_error&) {
      throw std::runtime_error(p.where() + ": expected one of " + choice_names<Prediction>());
    }
  }
  GaussianDiffusion d(cfg);
  d.set_normalizer(Normalizer::from_json(v.at("normalizer")));
  return d;
}

}  // namespace tdgr::diffusion
