#include "trainer/gan/wgan_gp.hpp"

#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/nn/gemm.hpp"
#include "trainer/stream.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tdgr::gan {

namespace {

template <class T>
void leaky(const nn::Matrix<T>& a, nn::Matrix<T>& h, double slope) {
  nn::LeakyReLU(slope).forward(a, h);
}

// LeakyReLU's slope at every pre-activation.
template <class T>
nn::Matrix<T> slopes(const nn::Matrix<T>& a, double slope) {
  return (a.array() > T(0)).select(nn::Matrix<T>::Ones(a.rows(), a.cols()), static_cast<T>(slope)).matrix();
}

}  // namespace

// ---- time embedding ------------------------------------------------------------------------------------

template <class T>
TimeEmbedding<T>::TimeEmbedding(int dim, int hidden, const std::string& name)
    : pos_(dim), l1_(dim, hidden, name + ".0"), l2_(hidden, dim, name + ".2") {}

template <class T>
void TimeEmbedding<T>::init(Rng& rng) {
  l1_.init(rng);
  l2_.init(rng);
}

template <class T>
void TimeEmbedding<T>::forward(const std::vector<double>& t, nn::Matrix<T>& e) {
  pos_.forward(t, p_);
  l1_.forward(p_, a_);
  mish_.forward(a_, h_);
  l2_.forward(h_, e);
}

template <class T>
void TimeEmbedding<T>::backward(const nn::Matrix<T>& de) {
  l2_.backward(h_, de, &dh_);
  mish_.backward(a_, h_, dh_, da_);
  l1_.backward(p_, da_, nullptr);
}

template <class T>
nn::ParamList<T> TimeEmbedding<T>::params() {
  nn::ParamList<T> p = l1_.params();
  for (auto* q : l2_.params()) p.push_back(q);
  return p;
}

template <class T>
void conditioned_input(const nn::Matrix<T>& x, const std::vector<int>& task, int num_tasks,
                       const nn::Matrix<T>* time, nn::Matrix<T>& in) {
  const Eigen::Index b = x.rows(), sd = x.cols(), td = time ? time->cols() : 0;
  if (static_cast<Eigen::Index>(task.size()) != b) throw std::logic_error("gan: one task per row");
  nn::ensure_shape(in, b, sd + num_tasks + td);
  in.setZero();
  in.leftCols(sd) = x;
  for (Eigen::Index r = 0; r < b; ++r) in(r, sd + task[static_cast<size_t>(r)]) = T(1);
  if (time) in.rightCols(td) = *time;
}

// ---- critic ----------------------------------------------------------------------------------------------

template <class T>
Critic<T>::Critic(const GanConfig& cfg, Rng& rng) : cfg_(cfg) {
  int in = cfg.state_dim + cfg.num_tasks + (cfg.time_conditioned ? cfg.time_dim : 0);
  int i = 0;
  for (int h : cfg.critic_hidden) {
    layers_.emplace_back(in, h, "critic." + std::to_string(i++));
    in = h;
  }
  layers_.emplace_back(in, 1, "critic." + std::to_string(i));
  for (auto& l : layers_) l.init(rng);
  if (cfg.time_conditioned) {
    time_ = TimeEmbedding<T>(cfg.time_dim, cfg.time_hidden, "critic.time");
    time_.init(rng);
  }
}

template <class T>
void Critic<T>::forward(const nn::Matrix<T>& x, const std::vector<int>& task, const std::vector<double>& t,
                        nn::Matrix<T>& d) {
  if (cfg_.time_conditioned) time_.forward(t, e_);
  conditioned_input(x, task, cfg_.num_tasks, cfg_.time_conditioned ? &e_ : nullptr, in_);
  const size_t hidden = layers_.size() - 1;
  a_.resize(hidden);
  h_.resize(hidden);
  const nn::Matrix<T>* cur = &in_;
  for (size_t l = 0; l < hidden; ++l) {
    layers_[l].forward(*cur, a_[l]);
    leaky(a_[l], h_[l], cfg_.slope);
    cur = &h_[l];
  }
  layers_.back().forward(*cur, d);
}

template <class T>
void Critic<T>::backward(const nn::Matrix<T>& dd, nn::Matrix<T>* dx) {
  const size_t hidden = layers_.size() - 1;
  nn::Matrix<T>& dh = dh_;
  nn::Matrix<T>& da = da_;
  layers_.back().backward(h_[hidden - 1], dd, &dh);
  for (size_t l = hidden; l-- > 0;) {
    nn::LeakyReLU(cfg_.slope).backward(a_[l], h_[l], dh, da);
    layers_[l].backward(l == 0 ? in_ : h_[l - 1], da,
                        (l == 0 && !dx && !cfg_.time_conditioned) ? nullptr : &dh);
  }
  if (cfg_.time_conditioned) time_.backward(dh.rightCols(cfg_.time_dim));
  if (dx) *dx = dh.leftCols(cfg_.state_dim);
}

template <class T>
T Critic<T>::gradient_penalty(const nn::Matrix<T>& x, const std::vector<int>& task,
                              const std::vector<double>& t, double lambda) {
  forward(x, task, t, dd_tmp_);
  const size_t hidden = layers_.size() - 1;
  const Eigen::Index b = x.rows(), sd = cfg_.state_dim;
  std::vector<nn::Matrix<T>> s(hidden), v(hidden);
  for (size_t l = 0; l < hidden; ++l) s[l] = slopes(a_[l], cfg_.slope);
  // v_L = s_L . w_o, v_l = s_l . (v_{l+1} W_{l+1}) (rows are samples)
  const auto& wo = layers_.back().weight.value;  // 1 x h_L
  v[hidden - 1] = (s[hidden - 1].array().rowwise() * wo.row(0).array()).matrix();
  for (size_t l = hidden - 1; l-- > 0;)
    v[l] = (s[l].array() * (v[l + 1] * layers_[l + 1].weight.value).array()).matrix();
  const auto w1x = layers_[0].weight.value.leftCols(sd);  // h_1 x sd
  const nn::Matrix<T> g = v[0] * w1x;                     // b x sd
  nn::Matrix<T> u(b, sd);
  T penalty = 0;
  for (Eigen::Index r = 0; r < b; ++r) {
    const T norm = g.row(r).norm();
    penalty += (norm - T(1)) * (norm - T(1));
    const T scale = norm > T(0) ? T(2) * (norm - T(1)) / norm : T(0);
    u.row(r) = scale * g.row(r);
  }
  const T k = static_cast<T>(lambda) / static_cast<T>(b);
  u *= k;  // the batch mean and lambda folded into the adjoint
  nn::product_into(layers_[0].weight.grad.leftCols(sd), v[0].transpose(), u, nn::Accumulate::Yes);
  nn::Matrix<T> q = (s[0].array() * (u * w1x.transpose()).array()).matrix();  // b x h_1
  for (size_t l = 0; l + 1 < hidden; ++l) {
    nn::product_into(layers_[l + 1].weight.grad, v[l + 1].transpose(), q, nn::Accumulate::Yes);
    q = (s[l + 1].array() * (q * layers_[l + 1].weight.value.transpose()).array()).matrix();
  }
  layers_.back().weight.grad.row(0) += q.colwise().sum();
  return penalty * static_cast<T>(lambda) / static_cast<T>(b);
}

template <class T>
nn::ParamList<T> Critic<T>::params() {
  nn::ParamList<T> p;
  for (auto& l : layers_)
    for (auto* q : l.params()) p.push_back(q);
  if (cfg_.time_conditioned)
    for (auto* q : time_.params()) p.push_back(q);
  return p;
}

// ---- generator -------------------------------------------------------------------------------------------

template <class T>
Generator<T>::Generator(const GanConfig& cfg, Rng& rng) : cfg_(cfg), act_(cfg.slope) {
  int in = cfg.noise_dim + cfg.num_tasks + (cfg.time_conditioned ? cfg.time_dim : 0);
  for (size_t i = 0; i < cfg.generator_hidden.size(); ++i) {
    const int h = cfg.generator_hidden[i];
    layers_.emplace_back(in, h, "generator." + std::to_string(i) + ".linear");
    if (i > 0) norms_.emplace_back(h, "generator." + std::to_string(i) + ".norm", cfg.bn_eps);
    in = h;
  }
  layers_.emplace_back(in, cfg.state_dim, "generator.out");
  for (auto& l : layers_) l.init(rng);
  if (cfg.time_conditioned) {
    time_ = TimeEmbedding<T>(cfg.time_dim, cfg.time_hidden, "generator.time");
    time_.init(rng);
  }
}

template <class T>
void Generator<T>::train(bool on) {
  for (auto& n : norms_) n.train(on);
}

template <class T>
void Generator<T>::forward(const nn::Matrix<T>& z, const std::vector<int>& task, const std::vector<double>& t,
                           nn::Matrix<T>& x) {
  if (cfg_.time_conditioned) time_.forward(t, e_);
  conditioned_input(z, task, cfg_.num_tasks, cfg_.time_conditioned ? &e_ : nullptr, in_);
  const size_t hidden = layers_.size() - 1;
  a_.resize(hidden);
  n_.resize(hidden);
  h_.resize(hidden);
  const nn::Matrix<T>* cur = &in_;
  for (size_t l = 0; l < hidden; ++l) {
    layers_[l].forward(*cur, a_[l]);
    const nn::Matrix<T>* pre = &a_[l];
    if (l > 0) {
      norms_[l - 1].forward(a_[l], n_[l]);
      pre = &n_[l];
    }
    act_.forward(*pre, h_[l]);
    cur = &h_[l];
  }
  layers_.back().forward(*cur, out_);
  nn::Tanh().forward(out_, x);
}

template <class T>
void Generator<T>::backward(const nn::Matrix<T>& dx) {
  const size_t hidden = layers_.size() - 1;
  nn::Matrix<T>& x = bx_;
  nn::Matrix<T>& dout = bdout_;
  nn::Matrix<T>& dh = bdh_;
  nn::Matrix<T>& dpre = bdpre_;
  nn::Matrix<T>& da = bda_;
  nn::Tanh().forward(out_, x);
  nn::Tanh().backward(out_, x, dx, dout);
  layers_.back().backward(h_[hidden - 1], dout, &dh);
  for (size_t l = hidden; l-- > 0;) {
    const nn::Matrix<T>& pre = l > 0 ? n_[l] : a_[l];
    act_.backward(pre, h_[l], dh, dpre);
    if (l > 0) {
      norms_[l - 1].backward(a_[l], dpre, &da);
    } else {
      da = dpre;
    }
    layers_[l].backward(l == 0 ? in_ : h_[l - 1], da, (l == 0 && !cfg_.time_conditioned) ? nullptr : &dh);
  }
  if (cfg_.time_conditioned) time_.backward(dh.rightCols(cfg_.time_dim));
}

template <class T>
nn::ParamList<T> Generator<T>::params() {
  nn::ParamList<T> p;
  for (size_t i = 0; i < layers_.size(); ++i) {
    for (auto* q : layers_[i].params()) p.push_back(q);
    if (i > 0 && i - 1 < norms_.size())
      for (auto* q : norms_[i - 1].params()) p.push_back(q);
  }
  if (cfg_.time_conditioned)
    for (auto* q : time_.params()) p.push_back(q);
  return p;
}

template <class T>
std::vector<std::pair<std::string, nn::Matrix<T>*>> Generator<T>::buffers() {
  std::vector<std::pair<std::string, nn::Matrix<T>*>> b;
  for (auto& n : norms_) {
    b.emplace_back(n.name() + ".running_mean", &n.running_mean);
    b.emplace_back(n.name() + ".running_var", &n.running_var);
  }
  return b;
}

template class TimeEmbedding<float>;
template class TimeEmbedding<double>;
template class Critic<float>;
template class Critic<double>;
template class Generator<float>;
template class Generator<double>;

// ---- the pair --------------------------------------------------------------------------------------------

namespace {

nn::AdamConfig adam_of(const GanConfig& c) {
  nn::AdamConfig a;
  a.lr = c.lr;
  a.beta1 = c.beta1;
  a.beta2 = c.beta2;
  return a;
}

void fill_normal(nn::Matrix<float>& z, diffusion::NormalStream& normal) {
  for (Eigen::Index i = 0; i < z.size(); ++i) z.data()[i] = static_cast<float>(normal.next());
}

}  // namespace

StateGan::StateGan(const GanConfig& cfg, std::uint64_t seed)
    : cfg_(cfg),
      init_rng_(derive_seed(seed, "gan/init")),
      gen_(cfg, init_rng_),
      critic_(cfg, init_rng_),
      gen_opt_(gen_.params(), adam_of(cfg)),
      critic_opt_(critic_.params(), adam_of(cfg)),
      max_length_(static_cast<size_t>(cfg.num_tasks), 0) {}

long long StateGan::num_params() { return nn::count_params(gen_.params()); }

void StateGan::record_real(const Dataset& ds, const std::vector<int>& trajectories) {
  const std::vector<int> task = trajectory_task_indices(ds);
  for (int i : trajectories) {
    int& m = max_length_[static_cast<size_t>(task[static_cast<size_t>(i)])];
    m = std::max(m, ds.trajectories[static_cast<size_t>(i)].length);
  }
}

std::vector<int> StateGan::seen_tasks() const {
  std::vector<int> s;
  for (int k = 0; k < cfg_.num_tasks; ++k)
    if (max_length_[static_cast<size_t>(k)] > 0) s.push_back(k);
  return s;
}

double StateGan::train(const WindowSet& data, long steps, std::uint64_t seed,
                       const std::function<void(long, long, double)>& on_progress, long report_every) {
  if (data.horizon != 1) throw std::logic_error("gan: trains on windows of one state");
  const Eigen::Index n = data.size();
  if (n < 2) throw std::runtime_error("gan: at least two training states are needed");
  const Eigen::Index bs = std::min<Eigen::Index>(cfg_.batch_size, n);
  Rng rng(derive_seed(seed, "gan/train"));
  diffusion::NormalStream normal(derive_seed(seed, "gan/train/noise"));
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Eigen::Index pos = n;  // reshuffle at the first batch
  nn::Matrix<float> real(bs, cfg_.state_dim), fake, mixed(bs, cfg_.state_dim), z(bs, cfg_.noise_dim), d, dd;
  std::vector<int> task(static_cast<size_t>(bs));
  std::vector<double> t(static_cast<size_t>(bs));
  const nn::ParamList<float> cp = critic_.params(), gp = gen_.params();
  nn::Matrix<float> dx;
  gen_.train(true);
  double loss_sum = 0, last = 0;
  long in_report = 0;
  for (long step = 1; step <= steps; ++step) {
    if (pos + bs > n) {  // a fresh shuffled pass (the last partial batch is dropped)
      for (Eigen::Index i = n - 1; i > 0; --i)
        std::swap(order[static_cast<size_t>(i)],
                  order[static_cast<size_t>(rng.next_u64() % static_cast<std::uint64_t>(i + 1))]);
      pos = 0;
    }
    for (Eigen::Index r = 0; r < bs; ++r) {
      const Eigen::Index i = order[static_cast<size_t>(pos + r)];
      real.row(r) = data.x.row(i);
      task[static_cast<size_t>(r)] = data.task[static_cast<size_t>(i)];
      t[static_cast<size_t>(r)] = data.start[static_cast<size_t>(i)];
    }
    pos += bs;
    fill_normal(z, normal);
    gen_.forward(z, task, t, fake);

    // critic: mean D(fake) - mean D(real) + penalty
    nn::zero_grads(cp);
    const float inv_b = 1.0f / static_cast<float>(bs);
    critic_.forward(fake, task, t, d);
    double loss = d.mean();
    critic_.backward(nn::Matrix<float>::Constant(bs, 1, inv_b), nullptr);
    critic_.forward(real, task, t, d);
    loss -= d.mean();
    critic_.backward(nn::Matrix<float>::Constant(bs, 1, -inv_b), nullptr);
    for (Eigen::Index r = 0; r < bs; ++r) {
      const float a = static_cast<float>(rng.uniform(0, 1));
      mixed.row(r) = a * real.row(r) + (1.0f - a) * fake.row(r);
    }
    loss += critic_.gradient_penalty(mixed, task, t, cfg_.gp_lambda);
    critic_opt_.step();

    // generator: -mean D(G(z)), every critic_steps steps, with the same z
    if (step % cfg_.critic_steps == 0) {
      nn::zero_grads(gp);
      gen_.forward(z, task, t, fake);
      critic_.forward(fake, task, t, d);
      critic_.backward(nn::Matrix<float>::Constant(bs, 1, -inv_b),
                       &dx);  // the critic's gradients are dropped
      gen_.backward(dx);
      gen_opt_.step();
    }
    loss_sum += loss;
    ++in_report;
    if (step % report_every == 0 || step == steps) {
      last = loss_sum / static_cast<double>(in_report);
      if (on_progress) on_progress(step, steps, last);
      loss_sum = 0;
      in_report = 0;
    }
  }
  return last;
}

WindowSet StateGan::sample(const std::vector<int>& tasks, const std::vector<double>& starts,
                           std::uint64_t seed) {
  const Eigen::Index n = static_cast<Eigen::Index>(tasks.size());
  WindowSet out;
  out.horizon = 1;
  out.resize(n);
  diffusion::NormalStream normal(derive_seed(seed, "gan/sample"));
  gen_.train(false);
  constexpr Eigen::Index kChunk = 1024;
  nn::Matrix<float> z, x;
  for (Eigen::Index from = 0; from < n; from += kChunk) {
    const Eigen::Index m = std::min(kChunk, n - from);
    z.resize(m, cfg_.noise_dim);
    fill_normal(z, normal);
    std::vector<int> task(tasks.begin() + from, tasks.begin() + from + m);
    std::vector<double> t(static_cast<size_t>(m), 0.0);
    if (cfg_.time_conditioned) std::copy(starts.begin() + from, starts.begin() + from + m, t.begin());
    gen_.forward(z, task, t, x);
    out.x.middleRows(from, m) = x;
    for (Eigen::Index r = 0; r < m; ++r) {
      out.cond.row(from + r).setZero();
      out.cond(from + r, task[static_cast<size_t>(r)]) = 1.0f;
      out.task[static_cast<size_t>(from + r)] = task[static_cast<size_t>(r)];
      out.start[static_cast<size_t>(from + r)] = t[static_cast<size_t>(r)];
    }
  }
  gen_.train(true);
  return out;
}

std::vector<ModelState> StateGan::save_state(const std::string& name) {
  ModelState g = capture_model(name, gen_.params(), &gen_opt_);
  for (auto& [n, m] : gen_.buffers()) g.buffers.push_back(tensor_of(n, *m));
  nn::Matrix<float> lengths(1, cfg_.num_tasks);
  for (int k = 0; k < cfg_.num_tasks; ++k)
    lengths(0, k) = static_cast<float>(max_length_[static_cast<size_t>(k)]);
  g.buffers.push_back(tensor_of("max_length", lengths));
  return {g, capture_model(name + "/critic", critic_.params(), &critic_opt_)};
}

void StateGan::load_state(const std::vector<ModelState>& models, const std::string& name,
                          const std::string& source) {
  const ModelState* g = nullptr;
  const ModelState* c = nullptr;
  for (const ModelState& m : models) {
    if (m.name == name) g = &m;
    if (m.name == name + "/critic") c = &m;
  }
  if (!g || !c)
    throw std::runtime_error(source + ": models: expected '" + name + "' and '" + name + "/critic'");
  restore_model(*g, gen_.params(), &gen_opt_, source);
  restore_model(*c, critic_.params(), &critic_opt_, source);
  auto find = [&](const std::string& n) -> const TensorData& {
    for (const TensorData& t : g->buffers)
      if (t.name == n) return t;
    throw std::runtime_error(source + ": model '" + name + "': no tensor '" + n + "'");
  };
  for (auto& [n, m] : gen_.buffers()) copy_into(find(n), *m, source);
  const TensorData& lengths = find("max_length");
  if (lengths.data.size() != static_cast<size_t>(cfg_.num_tasks))
    throw std::runtime_error(source + ": model '" + name + "': max_length: expected one per task");
  for (int k = 0; k < cfg_.num_tasks; ++k) {
    const float v = lengths.data[static_cast<size_t>(k)];
    if (!(v >= 0 && v < 1e6f) || v != std::floor(v))
      throw std::runtime_error(source + ": model '" + name + "': max_length: expected whole step counts");
    max_length_[static_cast<size_t>(k)] = static_cast<int>(v);
  }
}

}  // namespace tdgr::gan
