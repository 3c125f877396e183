// GaussianDiffusion: the cosine schedule, q_sample statistics, the normaliser, EMA, determinism of the
// samplers, and a known distribution: a small MlpDenoiser trained on a 2-D Gaussian mixture must give
// back its per-mode masses, means and covariances (DDPM and DDIM), and a small MMD.
#include <doctest/doctest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "trainer/diffusion/ema.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/diffusion/mlp_denoiser.hpp"
#include "trainer/diffusion/temporal_unet.hpp"

using namespace tdgr;
using namespace tdgr::diffusion;

namespace {

// ---------------------------------------------------------------------------------------------------
// The known distribution: 4 anisotropic Gaussian modes with unequal weights, inside [-1, 1]^2.
struct Mode {
  double w, mx, my, sx, sy;
};
constexpr std::array<Mode, 4> kModes = {{{0.40, -0.5, -0.5, 0.10, 0.07},
                                         {0.30, 0.5, -0.5, 0.07, 0.10},
                                         {0.20, -0.5, 0.5, 0.08, 0.08},
                                         {0.10, 0.5, 0.5, 0.10, 0.06}}};

MatF sample_mixture(int n, std::uint64_t seed) {
  NormalStream normal(seed);
  MatF x(n, 2);
  for (int i = 0; i < n; ++i) {
    double u = normal.rng().uniform();
    size_t k = 0;
    while (k + 1 < kModes.size() && u >= kModes[k].w) u -= kModes[k++].w;
    x(i, 0) = static_cast<float>(kModes[k].mx + kModes[k].sx * normal.next());
    x(i, 1) = static_cast<float>(kModes[k].my + kModes[k].sy * normal.next());
  }
  return x;
}

struct ModeStats {
  std::array<double, 4> mass{}, mx{}, my{}, sx{}, sy{}, cxy{};
  double off = 0;  // share of samples farther than 0.4 (4 to 7 sd) from every mode centre
};

ModeStats mode_stats(const MatF& x) {
  ModeStats s;
  std::array<int, 4> count{};
  std::array<double, 4> sxx{}, syy{}, sxy{};
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    size_t best = 0;
    double bd = 1e9;
    for (size_t k = 0; k < kModes.size(); ++k) {
      const double d = std::hypot(x(i, 0) - kModes[k].mx, x(i, 1) - kModes[k].my);
      if (d < bd) bd = d, best = k;
    }
    if (bd > 0.4) {
      s.off += 1;
      continue;
    }
    ++count[best];
    s.mx[best] += x(i, 0);
    s.my[best] += x(i, 1);
    sxx[best] += double(x(i, 0)) * x(i, 0);
    syy[best] += double(x(i, 1)) * x(i, 1);
    sxy[best] += double(x(i, 0)) * x(i, 1);
  }
  const double n = static_cast<double>(x.rows());
  s.off /= n;
  for (size_t k = 0; k < 4; ++k) {
    const double c = std::max(1, count[k]);
    s.mass[k] = count[k] / n;
    s.mx[k] /= c;
    s.my[k] /= c;
    s.sx[k] = std::sqrt(std::max(0.0, sxx[k] / c - s.mx[k] * s.mx[k]));
    s.sy[k] = std::sqrt(std::max(0.0, syy[k] / c - s.my[k] * s.my[k]));
    s.cxy[k] = sxy[k] / c - s.mx[k] * s.my[k];
  }
  return s;
}

// Unbiased MMD^2 with a Gaussian kernel of bandwidth h (about the modes' width).
double mmd2(const MatF& a, const MatF& b, double h = 0.1) {
  auto k = [h](const MatF& p, Eigen::Index i, const MatF& q, Eigen::Index j) {
    const double dx = p(i, 0) - q(j, 0), dy = p(i, 1) - q(j, 1);
    return std::exp(-(dx * dx + dy * dy) / (2 * h * h));
  };
  const Eigen::Index n = a.rows(), m = b.rows();
  double kaa = 0, kbb = 0, kab = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j) kaa += k(a, i, a, j);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      if (i != j) kbb += k(b, i, b, j);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) kab += k(a, i, b, j);
  return kaa / double(n * (n - 1)) + kbb / double(m * (m - 1)) - 2 * kab / double(n * m);
}

// Tolerances. Mass: the binomial sd of a mode's share is at most 0.025 with 400 samples, so 0.05 is 2
// sd of sampling error plus the model's. Means: a mode's sample mean has sd <= 0.1 / sqrt(40) = 0.016.
// Standard deviations as ratios to the truth (the smallest mode has ~40 samples: ~11% sampling error);
// the small net's error is largest on the narrowest axis of the lightest mode (worst ratios 1.2-1.45
// with DDPM and with the deterministic DDIM over training seeds 1-3; up to 1.8 with a 64-wide net), so
// the bounds are wide and the MMD below carries the overall check.
struct Tolerance {
  double off, mass, mean, std_lo, std_hi;
};

void check_mixture(const MatF& x, const char* what, const Tolerance& tol) {
  const ModeStats s = mode_stats(x);
  double worst_std = 1;
  for (size_t k = 0; k < 4; ++k)
    for (double r : {s.sx[k] / kModes[k].sx, s.sy[k] / kModes[k].sy})
      worst_std = std::fabs(std::log(r)) > std::fabs(std::log(worst_std)) ? r : worst_std;
  MESSAGE(std::string(what) << ": off-mode " << s.off << ", masses " << s.mass[0] << " " << s.mass[1] << " "
                            << s.mass[2] << " " << s.mass[3] << " (true 0.4 0.3 0.2 0.1), worst std ratio "
                            << worst_std);
  INFO(std::string(what) << ": off-mode share " << s.off);
  CHECK(s.off < tol.off);
  for (size_t k = 0; k < 4; ++k) {
    INFO("mode " << k << ": mass " << s.mass[k] << " mean (" << s.mx[k] << ", " << s.my[k] << ") std ("
                 << s.sx[k] << ", " << s.sy[k] << ") cov_xy " << s.cxy[k]);
    CHECK(std::fabs(s.mass[k] - kModes[k].w) < tol.mass);
    CHECK(std::fabs(s.mx[k] - kModes[k].mx) < tol.mean);
    CHECK(std::fabs(s.my[k] - kModes[k].my) < tol.mean);
    CHECK(s.sx[k] / kModes[k].sx > tol.std_lo);
    CHECK(s.sx[k] / kModes[k].sx < tol.std_hi);
    CHECK(s.sy[k] / kModes[k].sy > tol.std_lo);
    CHECK(s.sy[k] / kModes[k].sy < tol.std_hi);
    // axis-aligned modes: a sample correlation of ~40 points has sd ~0.16, so 0.45 is ~3 sd
    CHECK(std::fabs(s.cxy[k]) / (kModes[k].sx * kModes[k].sy) < 0.45);
  }
}

MlpDenoiserConfig small_net() {
  MlpDenoiserConfig cfg;
  cfg.data_dim = 2;
  cfg.cond_dim = 0;
  cfg.time_dim = 16;
  cfg.time_hidden = 32;
  cfg.hidden = {64, 64, 64};
  return cfg;
}

// Trained with the L2 loss, whose optimum is the posterior mean of the noise (the score): the
// reference's L1 loss fits the per-coordinate median instead, which over-weights the heavier modes of a
// mixture (seen here as masses ~0.47/0.08 for 0.40/0.10), so it is not used for the mass check. EMA of
// the weights over the last two thirds (decay 0.995 every step) smooths the Adam noise, as in the
// reference's trainer.
MlpDenoiser<float> train_on_mixture(GaussianDiffusion& diff, int steps, std::uint64_t seed) {
  MlpDenoiserConfig cfg = small_net();
  cfg.hidden = {96, 96, 96};
  MlpDenoiser<float> net(cfg);
  Rng rng(derive_seed(seed, "init"));
  net.init(rng);
  nn::AdamConfig ac;
  ac.lr = 3e-3;
  nn::Adam<float> opt(net.params(), ac);
  Ema<float> ema(net.params(), EmaConfig{0.995, 1, steps / 3});
  Rng train_rng(derive_seed(seed, "train"));
  for (int s = 0; s < steps; ++s) {
    const MatF x0 = sample_mixture(128, derive_seed(seed, static_cast<std::uint64_t>(s)));
    diff.train_step(net, opt, x0, nullptr, nullptr, train_rng);
    ema.update(s);
  }
  ema.swap();
  return net;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------------------

TEST_CASE("diffusion: cosine schedule") {
  const GaussianDiffusion d;  // T = 1000, s = 0.008
  const int T = d.timesteps();
  REQUIRE(T == 1000);
  const std::vector<double> abar = GaussianDiffusion::cosine_alphas_cumprod(T, 0.008);
  REQUIRE(abar.size() == 1001u);
  CHECK(abar[0] == 1.0);
  for (int k = 1; k <= T; ++k) CHECK(abar[size_t(k)] < abar[size_t(k - 1)]);
  CHECK(abar[size_t(T)] < 1e-30);

  const auto& b = d.betas();
  const auto& ac = d.alphas_cumprod();
  const auto& acp = d.alphas_cumprod_prev();
  // beta_0 from the closed form; betas grow; the last one is clipped at 0.9999 (unclipped ~1).
  const double pi = 3.14159265358979323846;
  const double c0 = std::cos(0.008 / 1.008 * pi / 2), c1 = std::cos((0.001 + 0.008) / 1.008 * pi / 2);
  CHECK(b[0] == doctest::Approx(1 - (c1 * c1) / (c0 * c0)).epsilon(1e-6));
  CHECK(b[0] > 0);
  CHECK(b[0] < 1e-4);
  for (int t = 1; t < T; ++t) CHECK(b[size_t(t)] >= b[size_t(t - 1)]);
  CHECK(b[size_t(T - 1)] == 0.9999f);
  CHECK(1 - abar[size_t(T)] / abar[size_t(T - 1)] > 0.9999);
  for (int t = 0; t < T - 1; ++t) CHECK(b[size_t(t)] < 0.9999f);
  // products of the clipped alphas, in double
  double prod = 1;
  for (int t = 0; t < T; ++t) {
    prod *= 1.0 - static_cast<double>(b[size_t(t)]);
    CHECK(ac[size_t(t)] == doctest::Approx(prod).epsilon(1e-4));
    CHECK(acp[size_t(t)] == (t == 0 ? 1.0f : ac[size_t(t - 1)]));
  }
  // unclipped steps follow abar itself
  CHECK(ac[500] == doctest::Approx(abar[501]).epsilon(1e-5));
  // posterior: zero variance at t = 0 (log clipped at 1e-20), coefficients 1 and 0 (output = x0)
  CHECK(d.posterior_variance()[0] == 0.0f);
  CHECK(d.posterior_log_variance_clipped()[0] == doctest::Approx(std::log(1e-20)));
  CHECK(d.posterior_mean_coef1()[0] == doctest::Approx(1.0));
  CHECK(d.posterior_mean_coef2()[0] == 0.0f);
  for (int t = 1; t < T; ++t) {
    const double var = d.posterior_variance()[size_t(t)];
    CHECK(var <= b[size_t(t)] * (1 + 1e-5));
    CHECK(var > 0);
  }
  // a different T keeps the same shape: abar at the same fraction of the schedule agrees
  const GaussianDiffusion d100(DiffusionConfig{100, 0.008, 0.9999, LossType::L1, true});
  CHECK(d100.alphas_cumprod()[49] == doctest::Approx(d.alphas_cumprod()[499]).epsilon(1e-4));
}

TEST_CASE("diffusion: DDIM timesteps") {
  const GaussianDiffusion d;
  const std::vector<int> s = d.ddim_timesteps(50);
  REQUIRE(s.size() == 50u);
  CHECK(s.front() == 999);
  CHECK(s.back() == 0);
  for (size_t i = 1; i < s.size(); ++i) {
    CHECK(s[i] < s[i - 1]);
    CHECK(s[i - 1] - s[i] >= 20);
    CHECK(s[i - 1] - s[i] <= 21);
  }
  CHECK(d.ddim_timesteps(1000).size() == 1000u);
  CHECK(d.ddim_timesteps(1) == std::vector<int>{999});
  CHECK_THROWS(d.ddim_timesteps(1001));
}

TEST_CASE("diffusion: normal stream and q_sample statistics") {
  NormalStream normal(5);
  const int n = 200000;
  double m1 = 0, m2 = 0, m4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = normal.next();
    m1 += z, m2 += z * z, m4 += z * z * z * z;
  }
  CHECK(std::fabs(m1 / n) < 0.01);
  CHECK(m2 / n == doctest::Approx(1.0).epsilon(0.01));
  CHECK(m4 / n == doctest::Approx(3.0).epsilon(0.03));

  const GaussianDiffusion d;
  for (int t : {0, 100, 500, 900, 999}) {
    const int B = 50000;
    MatF x0(B, 2), noise(B, 2), xt;
    x0.col(0).setConstant(0.3f);
    x0.col(1).setConstant(-0.7f);
    normal.fill(noise);
    const std::vector<double> ts(static_cast<size_t>(B), double(t));
    d.q_sample(x0, ts, noise, xt);
    const double ab = d.alphas_cumprod()[size_t(t)];
    for (int j = 0; j < 2; ++j) {
      const double mean = xt.col(j).cast<double>().mean();
      const double var = (xt.col(j).cast<double>().array() - mean).square().mean();
      INFO("t " << t << " dim " << j);
      CHECK(std::fabs(mean - std::sqrt(ab) * x0(0, j)) < 5 * std::sqrt((1 - ab) / B) + 1e-6);
      CHECK(var == doctest::Approx(1 - ab).epsilon(0.03));
    }
  }
}

TEST_CASE("diffusion: normaliser") {
  MatF data(3, 3);
  data << 0, 10, 5, 2, 20, 5, 1, 15, 5;
  Normalizer n = Normalizer::fit(data);
  MatF x = data;
  n.encode(x);
  CHECK(x.col(0).minCoeff() == doctest::Approx(-1));
  CHECK(x.col(0).maxCoeff() == doctest::Approx(1));
  CHECK(x(1, 1) == doctest::Approx(1));
  CHECK(x(0, 2) == doctest::Approx(0));  // constant dimension
  n.decode(x);
  CHECK((x - data).cwiseAbs().maxCoeff() < 1e-5f);
  const Normalizer back = Normalizer::from_json(json::parse(json::dump(n.to_json()), "n.json"));
  CHECK(back.enabled);
  CHECK(back.scale == n.scale);
  CHECK(back.offset == n.offset);
  Normalizer off;  // the default: identity
  MatF y = data;
  off.encode(y);
  CHECK(y == data);

  // Samples are decoded: even an untrained net's samples (clamped x0) land inside the fitted box.
  GaussianDiffusion d(DiffusionConfig{20, 0.008, 0.9999, LossType::L1, true});
  MatF wide(2, 2);
  wide << -3, 5, 4, 9;
  d.set_normalizer(Normalizer::fit(wide));
  MlpDenoiserConfig cfg = small_net();
  MlpDenoiser<float> net(cfg);
  Rng rng(1);
  net.init(rng);
  const SampleResult r = d.sample(net, 64, nullptr, nullptr, SampleOptions{});
  CHECK(r.x.col(0).minCoeff() >= -3.0001f);
  CHECK(r.x.col(0).maxCoeff() <= 4.0001f);
  CHECK(r.x.col(1).minCoeff() >= 4.9999f);
  CHECK(r.x.col(1).maxCoeff() <= 9.0001f);
  CHECK(r.x.col(0).maxCoeff() > 0);  // not collapsed onto one side
  const GaussianDiffusion d2 = GaussianDiffusion::from_json(json::parse(json::dump(d.to_json()), "d.json"));
  CHECK(d2.timesteps() == 20);
  CHECK(d2.normalizer().scale == d.normalizer().scale);
  CHECK(d2.betas() == d.betas());
}

TEST_CASE("diffusion: EMA") {
  nn::Param<float> p;
  p.resize(1, 2);
  p.value << 1, 2;
  Ema<float> ema({&p}, EmaConfig{0.5, 10, 20});
  p.value << 3, 4;
  ema.update(5);  // not a multiple of 10: nothing
  CHECK(ema.shadow()[0](0, 0) == 1);
  ema.update(10);  // below start: a plain copy
  CHECK(ema.shadow()[0](0, 0) == 3);
  p.value << 5, 8;
  ema.update(20);  // 0.5 * 3 + 0.5 * 5
  CHECK(ema.shadow()[0](0, 0) == 4);
  CHECK(ema.shadow()[0](0, 1) == 6);
  ema.swap();
  CHECK(p.value(0, 0) == 4);
  ema.swap();
  CHECK(p.value(0, 0) == 5);
  nn::Param<float> q;
  q.resize(1, 2);
  ema.copy_to({&q});
  CHECK(q.value(0, 1) == 6);
  const EmaConfig def;
  CHECK(def.decay == 0.995);
  CHECK(def.update_every == 10);
  CHECK(def.start_step == 2000);
}

TEST_CASE("diffusion: samplers are deterministic and independent of the thread count") {
  GaussianDiffusion d(DiffusionConfig{50, 0.008, 0.9999, LossType::L1, true});
  MlpDenoiserConfig cfg = small_net();
  cfg.traj_time = true;
  cfg.cond_dim = 2;
  MlpDenoiser<float> net(cfg);
  Rng rng(9);
  net.init(rng);
  const int n = 70;
  MatF cond = MatF::Zero(n, 2);
  std::vector<double> traj(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    cond(i, i % 2) = 1;
    traj[size_t(i)] = i;
  }
  for (Sampler s : {Sampler::DDPM, Sampler::DDIM}) {
    SampleOptions o;
    o.sampler = s;
    o.ddim_steps = 10;
    o.ddim_eta = s == Sampler::DDIM ? 0.5 : 0.0;  // eta > 0 so DDIM draws noise too
    o.chunk = 16;
    o.seed = 42;
    const SampleResult a = d.sample(net, n, &cond, &traj, o);
    CHECK(a.evals_per_sample == (s == Sampler::DDPM ? 50 : 10));
    const SampleResult b = d.sample(net, n, &cond, &traj, o);
    CHECK(a.x == b.x);
    o.threads = 2;
    const SampleResult c = d.sample(net, n, &cond, &traj, o);
    CHECK(a.x == c.x);
    o.threads = 3;
    CHECK(d.sample(net, n, &cond, &traj, o).x == a.x);
    // A different split changes nothing but float rounding of the products (same noise streams).
    o.chunk = 70;
    CHECK((d.sample(net, n, &cond, &traj, o).x - a.x).cwiseAbs().maxCoeff() < 1e-4f);
    o.seed = 43;
    CHECK(d.sample(net, n, &cond, &traj, o).x != a.x);
    // Sample i's noise depends on (seed, i) only: the first 20 of 70 equal 20 sampled alone.
    o.seed = 42;
    o.chunk = 16;
    MatF cond20 = cond.topRows(20);
    std::vector<double> traj20(traj.begin(), traj.begin() + 20);
    CHECK((d.sample(net, 20, &cond20, &traj20, o).x - a.x.topRows(20)).cwiseAbs().maxCoeff() < 1e-4f);
  }
  CHECK_THROWS_AS(d.sample(net, n, nullptr, &traj, SampleOptions{}), std::invalid_argument);
}

TEST_CASE("diffusion: training lowers the loss and average_loss is reproducible") {
  GaussianDiffusion d(DiffusionConfig{100, 0.008, 0.9999, LossType::L1, true});
  MlpDenoiser<float> net(small_net());
  Rng rng(2);
  net.init(rng);
  const MatF held = sample_mixture(512, 77);
  const double before = d.average_loss(net, held, nullptr, nullptr, 5);
  CHECK(d.average_loss(net, held, nullptr, nullptr, 5) == before);
  nn::AdamConfig ac;
  ac.lr = 2e-3;
  nn::Adam<float> opt(net.params(), ac);
  Rng tr(3);
  for (int s = 0; s < 300; ++s) d.train_step(net, opt, sample_mixture(128, 1000 + s), nullptr, nullptr, tr);
  const double after = d.average_loss(net, held, nullptr, nullptr, 5);
  CHECK(after < 0.85 * before);
  GaussianDiffusion l2(DiffusionConfig{100, 0.008, 0.9999, LossType::L2, true});
  CHECK(l2.average_loss(net, held, nullptr, nullptr, 5) > 0);
}

TEST_CASE("diffusion: DDIM with eta = 1 and K = T is the DDPM sampler") {
  // sigma_t^2 = (1 - abar_prev) / (1 - abar_t) * (1 - abar_t / abar_prev) is the posterior variance and
  // the DDIM mean equals the posterior mean, and both samplers draw noise at the same steps (none at
  // t = 0), so with the same per-sample streams the outputs agree up to float rounding.
  GaussianDiffusion d(DiffusionConfig{50, 0.008, 0.9999, LossType::L1, true});
  MlpDenoiser<float> net(small_net());
  Rng rng(4);
  net.init(rng);
  SampleOptions o;
  o.seed = 3;
  const MatF ddpm = d.sample(net, 100, nullptr, nullptr, o).x;
  o.sampler = Sampler::DDIM;
  o.ddim_steps = 50;
  o.ddim_eta = 1;
  const MatF ddim = d.sample(net, 100, nullptr, nullptr, o).x;
  CHECK((ddpm - ddim).cwiseAbs().maxCoeff() < 1e-3f);
  CHECK(ddpm.cwiseAbs().maxCoeff() <= 1.0f);  // the output is the clamped x0
}

TEST_CASE("diffusion: a 2-D Gaussian mixture is learnt (T = 1000 cosine, DDPM-1000 and DDIM-50)") {
  const auto t0 = std::chrono::steady_clock::now();
  const MatF truth = sample_mixture(1000, 123);
  // Calibration of the MMD threshold: a second draw of the true mixture stays far below it, the same
  // modes with equal weights (a 0.15 mass error on two modes) far above.
  const double null_mmd = mmd2(truth, sample_mixture(1000, 456));
  MatF wrong(1000, 2);
  {
    NormalStream normal(790);
    for (Eigen::Index i = 0; i < wrong.rows(); ++i) {
      const size_t k = static_cast<size_t>(i % 4);
      wrong(i, 0) = static_cast<float>(kModes[k].mx + kModes[k].sx * normal.next());
      wrong(i, 1) = static_cast<float>(kModes[k].my + kModes[k].sy * normal.next());
    }
  }
  const double wrong_mmd = mmd2(truth, wrong);
  const double threshold = 0.008;
  CHECK(std::fabs(null_mmd) < threshold / 2);
  CHECK(wrong_mmd > 2 * threshold);

  DiffusionConfig cfg;  // the real schedule, T = 1000
  cfg.loss = LossType::L2;
  GaussianDiffusion d(cfg);
  MlpDenoiser<float> net = train_on_mixture(d, 2500, 1);
  const double t_train = seconds_since(t0);
  SampleOptions o;
  o.sampler = Sampler::DDIM;
  o.ddim_steps = 50;
  o.seed = 7;
  const MatF ddim = d.sample(net, 1000, nullptr, nullptr, o).x;
  o.sampler = Sampler::DDPM;
  o.seed = 8;
  const MatF ddpm = d.sample(net, 400, nullptr, nullptr, o).x;
  const double m_ddim = mmd2(truth, ddim), m_ddpm = mmd2(truth, ddpm);
  MESSAGE("mixture: train " << t_train << " s, total " << seconds_since(t0) << " s; MMD^2 true/true "
                            << null_mmd << ", true/equal-weights " << wrong_mmd << ", DDIM-50 " << m_ddim
                            << ", DDPM-1000 " << m_ddpm << " (threshold " << threshold << ")");
  check_mixture(ddpm, "DDPM 1000 steps", Tolerance{0.03, 0.05, 0.045, 0.65, 1.7});
  check_mixture(ddim, "DDIM 50 steps", Tolerance{0.05, 0.05, 0.045, 0.55, 2.0});
  CHECK(m_ddim < threshold);
  CHECK(m_ddpm < threshold);
}

// The failure that x0 prediction fixes: a CPU-sized U-net (width 32 < 39 state channels) predicting
// epsilon cannot even learn one fixed 39 x 16 window (its samples stay noise), while the same net
// predicting x0 reproduces it. The window is one data point, so a learnt model must return it.
TEST_CASE("diffusion: x0 prediction learns a fixed window that epsilon prediction misses at CPU width") {
  const int H = 16, C = 39, B = 16;
  MatF x0(B, C * H), cond = MatF::Zero(B, 10);
  std::vector<double> traj(B, 0.0);
  for (int i = 0; i < B; ++i) {
    cond(i, 0) = 1;
    for (int c = 0; c < C; ++c)
      for (int h = 0; h < H; ++h) x0(i, c * H + h) = static_cast<float>(0.8 * std::sin(0.3 * c + 0.1 * h));
  }
  auto sample_error = [&](Prediction p, bool input_skip = false) {
    TemporalUnetConfig u = TemporalUnetConfig::small();
    u.dim = 16;
    u.dim_mults = {1, 2};
    u.input_skip = input_skip;
    TemporalUnet<float> net(u, 1);
    DiffusionConfig dc;
    dc.timesteps = 50;
    dc.prediction = p;
    GaussianDiffusion d(dc);
    nn::Adam<float> opt(net.params(), nn::AdamConfig{2e-3});
    Rng rng(5);
    for (int s = 0; s < 300; ++s) d.train_step(net, opt, x0, &cond, &traj, rng);
    SampleOptions so;
    so.sampler = Sampler::DDIM;
    so.ddim_steps = 10;
    const MatF c4 = cond.topRows(4);
    const std::vector<double> t4(4, 0.0);
    const MatF s = d.sample(net, 4, &c4, &t4, so).x;
    return (s.rowwise() - x0.row(0)).cwiseAbs().mean();
  };
  const double mean_abs = x0.row(0).cwiseAbs().mean();
  const double err_x0 = sample_error(Prediction::X0), err_eps = sample_error(Prediction::Epsilon);
  CAPTURE(err_x0);
  CAPTURE(err_eps);
  CHECK(err_x0 < 0.1 * mean_abs);
  CHECK(err_eps > 0.5 * mean_abs);
  // Neither the input skip into the final conv (an identity path for the noise, but with one weight
  // for every noise level, where epsilon = (x_t - sqrt(abar) x0) / sqrt(1 - abar) needs a different
  // one at each) nor v prediction rescues the 32-wide net in this budget: measured 0.74 and 0.50
  // against x0's 0.003 (mean |x0| 0.52). x0 prediction is the CPU presets' choice.
  const double err_eps_skip = sample_error(Prediction::Epsilon, true), err_v = sample_error(Prediction::V);
  MESSAGE("fixed window, mean |x0| " << mean_abs << ": x0 " << err_x0 << ", epsilon " << err_eps
                                     << ", epsilon + input skip " << err_eps_skip << ", v " << err_v);
  CHECK(err_x0 < 0.1 * std::min(err_eps_skip, err_v));
}
