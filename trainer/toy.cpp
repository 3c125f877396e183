#include "trainer/toy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tdgr/rng.hpp"
#include "trainer/diffusion/ema.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/diffusion/mlp_denoiser.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/linear.hpp"
#include "trainer/nn/losses.hpp"
#include "trainer/svg.hpp"

namespace tdgr {

namespace {

using diffusion::MatF;
using Point = std::array<double, 2>;
using Path = std::vector<Point>;

// ---------------------------------------------------------------------------------------------------
// The path: a zig-zag through five waypoints whose turns get wider (about 11, 21 and 35 degrees), so the
// first turn is the sharpest. The demonstrator slows down for the turns, as an agent would: its speed
// along the path is 1/4 at a turn and rises linearly to 1 over an arc length of 0.3 on either side.
// p(t), t = 0 .. N-1, is the position after t equal time steps.
Path true_path(int n) {
  const std::vector<Point> w = {{-0.8, 0.8}, {0.8, 0.7}, {-0.8, 0.5}, {0.8, 0.1}, {-0.8, -0.5}};
  std::vector<double> cum = {0};
  for (size_t i = 1; i < w.size(); ++i)
    cum.push_back(cum.back() + std::hypot(w[i][0] - w[i - 1][0], w[i][1] - w[i - 1][1]));
  auto at = [&](double s) -> Point {
    size_t k = 1;
    while (k + 1 < w.size() && s > cum[k]) ++k;
    const double a = std::clamp((s - cum[k - 1]) / (cum[k] - cum[k - 1]), 0.0, 1.0);
    return {w[k - 1][0] + a * (w[k][0] - w[k - 1][0]), w[k - 1][1] + a * (w[k][1] - w[k - 1][1])};
  };
  auto speed = [&](double s) {
    double d = 1e9;
    for (size_t k = 1; k + 1 < w.size(); ++k) d = std::min(d, std::fabs(s - cum[k]));
    return 0.25 + 0.75 * std::min(1.0, d / 0.3);
  };
  // time(s) = integral ds / speed(s) on a fine grid, then invert at N equally spaced times.
  const int grid = 20000;
  std::vector<double> time(grid + 1, 0.0);
  const double ds = cum.back() / grid;
  for (int i = 1; i <= grid; ++i) time[size_t(i)] = time[size_t(i - 1)] + ds / speed((i - 0.5) * ds);
  Path p;
  size_t j = 0;
  for (int t = 0; t < n; ++t) {
    const double target = time.back() * t / (n - 1);
    while (j + 1 < time.size() && time[j + 1] < target) ++j;
    const double frac = j + 1 < time.size() ? (target - time[j]) / (time[j + 1] - time[j]) : 0.0;
    p.push_back(at((static_cast<double>(j) + std::clamp(frac, 0.0, 1.0)) * ds));
  }
  return p;
}

double dist(const Point& a, const Point& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

double dist_to_polyline(const Point& q, const Path& p) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const double dx = p[i + 1][0] - p[i][0], dy = p[i + 1][1] - p[i][1];
    const double len2 = dx * dx + dy * dy;
    double a = len2 > 0 ? ((q[0] - p[i][0]) * dx + (q[1] - p[i][1]) * dy) / len2 : 0;
    a = std::clamp(a, 0.0, 1.0);
    best = std::min(best, std::hypot(q[0] - (p[i][0] + a * dx), q[1] - (p[i][1] + a * dy)));
  }
  return best;
}

// ---------------------------------------------------------------------------------------------------
// CRIL's dynamics model: MLP state -> absolute next state, ReLU, MSE.
class DynamicsMlp {
 public:
  DynamicsMlp(const std::vector<int>& hidden, Rng& rng) {
    int in = 2;
    for (size_t i = 0; i < hidden.size(); ++i) {
      layers_.emplace_back(in, hidden[i], "dyn." + std::to_string(i));
      in = hidden[i];
    }
    layers_.emplace_back(in, 2, "dyn.out");
    for (auto& l : layers_) l.init(rng);
    in_.resize(layers_.size());
    pre_.resize(layers_.size());
  }
  void forward(const MatF& x, MatF& y) {
    in_[0] = x;
    const size_t L = layers_.size();
    for (size_t i = 0; i + 1 < L; ++i) {
      layers_[i].forward(in_[i], pre_[i]);
      nn::ReLU().forward(pre_[i], in_[i + 1]);
    }
    layers_[L - 1].forward(in_[L - 1], y);
  }
  void backward(const MatF& dy) {
    const size_t L = layers_.size();
    layers_[L - 1].backward(in_[L - 1], dy, &dh_);
    for (size_t i = L - 1; i-- > 0;) {
      nn::ReLU().backward(pre_[i], in_[i + 1], dh_, dpre_);
      layers_[i].backward(in_[i], dpre_, i > 0 ? &dh_ : nullptr);
    }
  }
  nn::ParamList<float> params() {
    nn::ParamList<float> ps;
    for (auto& l : layers_) {
      ps.push_back(&l.weight);
      ps.push_back(&l.bias);
    }
    return ps;
  }

 private:
  std::vector<nn::Linear<float>> layers_;
  std::vector<MatF> in_, pre_;
  MatF dh_, dpre_;
};

diffusion::MlpDenoiserConfig toy_denoiser(bool traj_time) {
  diffusion::MlpDenoiserConfig c;
  c.data_dim = 2;
  c.cond_dim = 0;
  c.time_dim = 32;
  c.time_hidden = 128;
  c.traj_time = traj_time;
  c.hidden = {128, 128, 128};
  return c;
}

// Trains a denoiser on rows of `data` (with their trajectory timesteps when the net uses them), with
// EMA over the second half; returns the EMA weights in the net.
void train_generator(diffusion::GaussianDiffusion& diff, diffusion::MlpDenoiser<float>& net, const MatF& data,
                     const std::vector<double>& traj, int steps, std::uint64_t seed) {
  Rng rng(derive_seed(seed, "init"));
  net.init(rng);
  nn::AdamConfig ac;
  ac.lr = 1e-3;
  nn::Adam<float> opt(net.params(), ac);
  diffusion::Ema<float> ema(net.params(), diffusion::EmaConfig{0.995, 1, steps / 2});
  Rng batch_rng(derive_seed(seed, "batches")), noise_rng(derive_seed(seed, "noise"));
  const int B = 256;
  MatF x(B, 2);
  std::vector<double> tt(B);
  for (int s = 0; s < steps; ++s) {
    for (int b = 0; b < B; ++b) {
      const Eigen::Index i =
          static_cast<Eigen::Index>(batch_rng.uniform() * static_cast<double>(data.rows()));
      x.row(b) = data.row(i);
      if (net.uses_traj_time()) tt[static_cast<size_t>(b)] = traj[static_cast<size_t>(i)];
    }
    diff.train_step(net, opt, x, nullptr, net.uses_traj_time() ? &tt : nullptr, noise_rng);
    ema.update(s);
  }
  ema.swap();
}

Path rows_to_path(const MatF& m, Eigen::Index begin, Eigen::Index n) {
  Path p;
  for (Eigen::Index i = begin; i < begin + n; ++i) p.push_back({m(i, 0), m(i, 1)});
  return p;
}

struct ReplayMetrics {
  double path_dist, time_dist, uncovered;
  int longest_gap;
};

ReplayMetrics measure(const Path& gen, const Path& truth, bool time_indexed, double radius) {
  ReplayMetrics m{0, 0, 0, 0};
  for (const Point& g : gen) m.path_dist += dist_to_polyline(g, truth);
  m.path_dist /= static_cast<double>(gen.size());
  if (time_indexed) {
    for (size_t t = 0; t < truth.size(); ++t) m.time_dist += dist(gen[t], truth[t]);
    m.time_dist /= static_cast<double>(truth.size());
  }
  int run = 0, uncovered = 0;
  for (const Point& p : truth) {
    bool covered = false;
    for (const Point& g : gen) covered = covered || dist(g, p) <= radius;
    if (covered) {
      run = 0;
    } else {
      ++uncovered;
      m.longest_gap = std::max(m.longest_gap, ++run);
    }
  }
  m.uncovered = static_cast<double>(uncovered) / static_cast<double>(truth.size());
  return m;
}

ToyMethodResult summarise(const std::string& key, const std::string& label, const std::vector<Path>& replays,
                          const Path& truth, bool time_indexed, double radius, bool reference) {
  ToyMethodResult r;
  r.key = key;
  r.label = label;
  r.reference = reference;
  r.shown = replays.front();
  std::vector<ReplayMetrics> ms;
  for (const Path& g : replays) ms.push_back(measure(g, truth, time_indexed, radius));
  auto mean_sd = [&](auto get, double& mean, double& sd) {
    mean = 0;
    for (const auto& m : ms) mean += get(m);
    mean /= static_cast<double>(ms.size());
    sd = 0;
    for (const auto& m : ms) sd += (get(m) - mean) * (get(m) - mean);
    sd = ms.size() > 1 ? std::sqrt(sd / static_cast<double>(ms.size() - 1)) : 0;
  };
  mean_sd([](const ReplayMetrics& m) { return m.path_dist; }, r.path_dist, r.path_dist_sd);
  if (time_indexed) mean_sd([](const ReplayMetrics& m) { return m.time_dist; }, r.time_dist, r.time_dist_sd);
  mean_sd([](const ReplayMetrics& m) { return m.uncovered; }, r.uncovered, r.uncovered_sd);
  double sd = 0;
  mean_sd([](const ReplayMetrics& m) { return static_cast<double>(m.longest_gap); }, r.longest_gap, sd);
  return r;
}

}  // namespace

// -----------------------------------------------------------------------------------------------------

ToyResult run_toy_experiment(const ToyOptions& opt, const std::function<void(const std::string&)>& log) {
  if (opt.timesteps < 10 || opt.demos < 2 || opt.replays < 1 || opt.noise < 0 || opt.radius <= 0)
    throw std::invalid_argument("toy: bad options");
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) {
    if (!log) return;
    char buf[32];
    std::snprintf(buf, sizeof buf, "[%6.1f s] ",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    log(buf + s);
  };
  const int N = opt.timesteps, M = opt.demos, R = opt.replays;
  ToyResult res;
  res.truth = true_path(N);

  // Demonstrations: the path plus independent Gaussian noise at every step; R more are held out for
  // the "one demonstration" reference row.
  diffusion::NormalStream demo_noise(derive_seed(opt.seed, "demos"));
  std::vector<Path> demos(static_cast<size_t>(M + R));
  for (Path& d : demos)
    for (const Point& p : res.truth)
      d.push_back({p[0] + opt.noise * demo_noise.next(), p[1] + opt.noise * demo_noise.next()});
  for (int i = 0; i < std::min(M, 12); ++i) res.demos_shown.push_back(demos[static_cast<size_t>(i)]);

  MatF states(static_cast<Eigen::Index>(M) * N, 2), starts(M, 2),
      cur(static_cast<Eigen::Index>(M) * (N - 1), 2), next(static_cast<Eigen::Index>(M) * (N - 1), 2);
  std::vector<double> state_t;
  for (int i = 0; i < M; ++i)
    for (int t = 0; t < N; ++t) {
      const Point& s = demos[static_cast<size_t>(i)][static_cast<size_t>(t)];
      const Eigen::Index row = static_cast<Eigen::Index>(i) * N + t;
      states(row, 0) = static_cast<float>(s[0]);
      states(row, 1) = static_cast<float>(s[1]);
      state_t.push_back(t);
      if (t == 0) starts.row(i) = states.row(row);
      if (t + 1 < N) {
        const Point& s1 = demos[static_cast<size_t>(i)][static_cast<size_t>(t + 1)];
        const Eigen::Index r = static_cast<Eigen::Index>(i) * (N - 1) + t;
        cur(r, 0) = static_cast<float>(s[0]);
        cur(r, 1) = static_cast<float>(s[1]);
        next(r, 0) = static_cast<float>(s1[0]);
        next(r, 1) = static_cast<float>(s1[1]);
      }
    }
  say("data: " + std::to_string(M) + " demonstrations of " + std::to_string(N) + " steps");

  diffusion::DiffusionConfig dc;
  dc.timesteps = opt.diffusion_T;  // cosine, L1, clamped x0: the reference process
  if (opt.l2) dc.loss = diffusion::LossType::L2;
  diffusion::GaussianDiffusion diff(dc);
  diffusion::SampleOptions so;
  so.threads = opt.threads;

  // t-DGR: states conditioned on their trajectory timestep; one sample per timestep per replay.
  diffusion::MlpDenoiser<float> tdgr_net(toy_denoiser(true));
  train_generator(diff, tdgr_net, states, state_t, opt.diffusion_steps, derive_seed(opt.seed, "tdgr"));
  say("t-DGR generator trained");
  std::vector<double> want_t;
  for (int r = 0; r < R; ++r)
    for (int t = 0; t < N; ++t) want_t.push_back(t);
  so.seed = derive_seed(opt.seed, "tdgr-sample");
  const MatF tdgr_x = diff.sample(tdgr_net, R * N, nullptr, &want_t, so).x;
  say("t-DGR sampled");

  // DGR: unconditional over all states; N i.i.d. samples per replay.
  diffusion::MlpDenoiser<float> dgr_net(toy_denoiser(false));
  train_generator(diff, dgr_net, states, state_t, opt.diffusion_steps, derive_seed(opt.seed, "dgr"));
  say("DGR generator trained");
  so.seed = derive_seed(opt.seed, "dgr-sample");
  const MatF dgr_x = diff.sample(dgr_net, R * N, nullptr, nullptr, so).x;
  say("DGR sampled");

  // CRIL: start-state generator + dynamics model, rolled out.
  diffusion::MlpDenoiser<float> start_net(toy_denoiser(false));
  train_generator(diff, start_net, starts, {}, opt.start_steps, derive_seed(opt.seed, "cril-start"));
  so.seed = derive_seed(opt.seed, "cril-sample");
  const MatF start_x = diff.sample(start_net, R, nullptr, nullptr, so).x;
  Rng dyn_rng(derive_seed(opt.seed, "cril-dynamics"));
  DynamicsMlp dyn({128, 128, 128}, dyn_rng);
  {
    nn::AdamConfig ac;
    ac.lr = 1e-3;
    nn::Adam<float> adam(dyn.params(), ac);
    const int B = 256;
    MatF x(B, 2), y(B, 2), pred, dpred;
    for (int s = 0; s < opt.dynamics_steps; ++s) {
      for (int b = 0; b < B; ++b) {
        const Eigen::Index i = static_cast<Eigen::Index>(dyn_rng.uniform() * static_cast<double>(cur.rows()));
        x.row(b) = cur.row(i);
        y.row(b) = next.row(i);
      }
      nn::zero_grads(dyn.params());
      dyn.forward(x, pred);
      nn::mse_loss(pred, y, &dpred);
      dyn.backward(dpred);
      adam.step();
    }
  }
  MatF roll(R, 2), rolled;
  roll = start_x;
  std::vector<Path> cril(static_cast<size_t>(R));
  for (int t = 0; t < N; ++t) {
    for (int r = 0; r < R; ++r) cril[static_cast<size_t>(r)].push_back({roll(r, 0), roll(r, 1)});
    if (t + 1 < N) {
      dyn.forward(roll, rolled);
      roll = rolled;
    }
  }
  say("CRIL trained and rolled out");

  std::vector<Path> tdgr_rep, dgr_rep, iid_rep, demo_rep;
  Rng pick(derive_seed(opt.seed, "reference"));
  for (int r = 0; r < R; ++r) {
    tdgr_rep.push_back(rows_to_path(tdgr_x, static_cast<Eigen::Index>(r) * N, N));
    dgr_rep.push_back(rows_to_path(dgr_x, static_cast<Eigen::Index>(r) * N, N));
    Path iid;
    for (int k = 0; k < N; ++k) {
      const Eigen::Index i = static_cast<Eigen::Index>(pick.uniform() * static_cast<double>(states.rows()));
      iid.push_back({states(i, 0), states(i, 1)});
    }
    iid_rep.push_back(iid);
    demo_rep.push_back(demos[static_cast<size_t>(M + r)]);
  }
  const double rad = opt.radius;
  res.methods.push_back(summarise("cril", "autoregressive (CRIL)", cril, res.truth, true, rad, false));
  res.methods.push_back(summarise("dgr", "i.i.d. states (DGR)", dgr_rep, res.truth, false, rad, false));
  res.methods.push_back(
      summarise("tdgr", "timestep-conditioned (t-DGR)", tdgr_rep, res.truth, true, rad, false));
  res.methods.push_back(summarise("data_iid", "real states, i.i.d.", iid_rep, res.truth, false, rad, true));
  res.methods.push_back(
      summarise("data_demo", "a held-out demonstration", demo_rep, res.truth, true, rad, true));
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// -----------------------------------------------------------------------------------------------------

json::Value ToyResult::to_json(const ToyOptions& opt) const {
  auto points = [](const std::vector<Point>& p) {
    json::Value a = json::Value::array();
    for (const Point& q : p) a.push_back(json::Value::array({q[0], q[1]}));
    return a;
  };
  json::Value cfg = json::Value::object({{"seed", opt.seed},
                                         {"timesteps", opt.timesteps},
                                         {"demos", opt.demos},
                                         {"noise_sd", opt.noise},
                                         {"coverage_radius", opt.radius},
                                         {"replays", opt.replays},
                                         {"diffusion_T", opt.diffusion_T},
                                         {"sampler", "ddpm"},
                                         {"diffusion_train_steps", opt.diffusion_steps},
                                         {"start_state_train_steps", opt.start_steps},
                                         {"dynamics_train_steps", opt.dynamics_steps}});
  json::Value methods = json::Value::array();
  for (const ToyMethodResult& m : this->methods) {
    json::Value v = json::Value::object({{"key", m.key},
                                         {"label", m.label},
                                         {"reference", m.reference},
                                         {"path_distance", m.path_dist},
                                         {"path_distance_sd", m.path_dist_sd}});
    if (m.time_dist >= 0) {
      v.set("time_distance", m.time_dist);
      v.set("time_distance_sd", m.time_dist_sd);
    } else {
      v.set("time_distance", nullptr);
    }
    v.set("uncovered", m.uncovered);
    v.set("uncovered_sd", m.uncovered_sd);
    v.set("longest_gap", m.longest_gap);
    v.set("replay0", points(m.shown));
    methods.push_back(std::move(v));
  }
  json::Value v = json::Value::object({{"experiment", "toy"}});
  v.set("config", std::move(cfg));
  v.set(
      "metrics_definition",
      "per replay of N points, mean (sd) over replays: path_distance = mean distance of generated points to "
      "the true path polyline; time_distance = mean |g_t - p(t)|; uncovered = share of true timesteps with "
      "no "
      "generated point within coverage_radius; longest_gap = longest run of uncovered timesteps");
  v.set("true_path", points(truth));
  v.set("methods", std::move(methods));
  v.set("seconds", seconds);
  return v;
}

// -----------------------------------------------------------------------------------------------------

std::string toy_svg(const ToyResult& r, const ToyOptions& opt) {
  const double panel = 330, margin = 20, title_h = 54;
  const int panels = 3;
  const double width = panels * panel + (panels + 1) * margin;
  const double lo = -1.0, hi = 1.0, inner = panel - 20;
  const double px_per_unit = inner / (hi - lo);
  const char* colours[3] = {"#d62728", "#1f77b4", "#2ca02c"};
  auto gray = [](int g) {
    char buf[24];
    std::snprintf(buf, sizeof buf, "rgb(%d,%d,%d)", g, g, g);
    return std::string(buf);
  };
  auto fixed = [](const char* f, double a, double b = 0, double c = 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return std::string(buf);
  };

  // The legend: items of a swatch and a label, laid out in rows that wrap inside the picture's width.
  struct Item {
    int swatch;  // 0 path, 1 demonstrations, 2 uncovered, 3 + k method k
    std::string label;
  };
  std::vector<Item> items{
      {0, "ground truth path (dark = start, light = end)"},
      {1, "noisy demonstrations (" + std::to_string(r.demos_shown.size()) + " of " +
              std::to_string(opt.demos) + " shown)"},
      {2, "true timestep not covered (no generated point within r = " + fixed("%.3g", opt.radius) + ")"},
      {3, "CRIL: start-state diffusion + dynamics MLP rollout (joined in time order)"},
      {4, "DGR: i.i.d. samples of an unconditional diffusion model"},
      {5, "t-DGR: one sample per timestep t (joined in time order)"}};
  const double swatch_w = 46, gap = 26, row_h = 24, font = 12;
  std::vector<std::pair<double, double>> at;  // each item's (x, row)
  double x = margin + 10, row = 0;
  for (const Item& it : items) {
    const double w = swatch_w + svg::text_width(it.label, font);
    if (x > margin + 10 && x + w > width - margin) x = margin + 10, row += 1;
    at.push_back({x, row});
    x += w + gap;
  }
  const double legend_top = title_h + panel + 26;
  const double height = legend_top + row_h * (row + 1) + 24;

  svg::Document d(width, height);
  for (int k = 0; k < panels; ++k) {
    const ToyMethodResult& m = r.methods[static_cast<size_t>(k)];
    const double x0 = margin + k * (panel + margin), y0 = title_h;
    auto X = [&](double v) { return x0 + 10 + (std::clamp(v, -1.05, 1.05) - lo) / (hi - lo) * inner; };
    auto Y = [&](double v) { return y0 + 10 + (hi - std::clamp(v, -1.05, 1.05)) / (hi - lo) * inner; };
    d.rect(x0, y0, panel, panel, "#fafafa", "#999");
    d.text(x0 + panel / 2, y0 - 30, m.label, {15, "middle", colours[k], true});
    const std::string metrics = m.time_dist >= 0
                                    ? fixed("path dist %.3f, time dist %.3f, uncovered %.0f%%", m.path_dist,
                                            m.time_dist, 100 * m.uncovered)
                                    : fixed("path dist %.3f, uncovered %.0f%% (longest gap %.1f)",
                                            m.path_dist, 100 * m.uncovered, m.longest_gap);
    d.text(x0 + panel / 2, y0 - 12, metrics, {11.5, "middle", "#333"});
    for (const auto& demo : r.demos_shown)
      for (const Point& p : demo) d.circle(X(p[0]), Y(p[1]), 1.1, "#c8c8c8");
    // the true path, dark (start) to light (end)
    const size_t n = r.truth.size();
    for (size_t i = 0; i + 1 < n; ++i)
      d.line(X(r.truth[i][0]), Y(r.truth[i][1]), X(r.truth[i + 1][0]), Y(r.truth[i + 1][1]),
             gray(static_cast<int>(25 + 190.0 * static_cast<double>(i) / static_cast<double>(n - 2))), 4);
    // uncovered true timesteps of the shown replay: dashed circles of radius r
    for (const Point& p : r.truth) {
      bool covered = false;
      for (const Point& q : m.shown) covered = covered || dist(p, q) <= opt.radius;
      if (!covered) d.circle(X(p[0]), Y(p[1]), opt.radius * px_per_unit, "none", "#ff7f0e", 1.3, "2.5,2");
    }
    // generated points (replay 0); time-indexed ones joined in time order
    std::vector<std::pair<double, double>> pts;
    for (const Point& p : m.shown) pts.push_back({X(p[0]), Y(p[1])});
    if (m.time_dist >= 0) d.polyline(pts, colours[k], 1.4, "", 0.8);
    for (const auto& [px, py] : pts) d.circle(px, py, 2.6, colours[k], "none", 1, "", 0.9);
  }
  for (size_t i = 0; i < items.size(); ++i) {
    const double lx = at[i].first, ly = legend_top + row_h * at[i].second;
    switch (items[i].swatch) {
      case 0:
        for (int j = 0; j < 3; ++j) d.line(lx + 14 * j, ly, lx + 14 * (j + 1), ly, gray(25 + 95 * j), 4);
        break;
      case 1:
        d.circle(lx + 14, ly, 2, "#c8c8c8");
        d.circle(lx + 24, ly - 2, 2, "#c8c8c8");
        break;
      case 2:
        d.circle(lx + 20, ly, opt.radius * px_per_unit, "none", "#ff7f0e", 1.3, "2.5,2");
        break;
      default:
        d.circle(lx + 20, ly, 3, colours[items[i].swatch - 3]);
    }
    d.text(lx + swatch_w, ly + 4, items[i].label, {font});
  }
  d.text(margin, height - 8,
         std::to_string(opt.timesteps) + " timesteps, " + std::to_string(opt.demos) +
             " demonstrations, noise sd " + fixed("%.3g", opt.noise) + "; metrics averaged over " +
             std::to_string(opt.replays) + " replays, the first one drawn; seed " + std::to_string(opt.seed),
         {10, "start", "#666"});
  return d.str();
}

}  // namespace tdgr
