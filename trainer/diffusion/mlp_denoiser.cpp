#include "trainer/diffusion/mlp_denoiser.hpp"

#include <stdexcept>
#include <string>

namespace tdgr::diffusion {

template <class T>
void MlpDenoiser<T>::TimeMlp::forward(const nn::SinusoidalPosEmb& emb, const std::vector<double>& t) {
  emb.forward(t, sin);
  fc1.forward(sin, pre);
  nn::Mish().forward(pre, act);
  fc2.forward(act, out);
}

template <class T>
void MlpDenoiser<T>::TimeMlp::backward() {
  fc2.backward(act, d_out, &d_act);
  nn::Mish().backward(pre, act, d_act, d_pre);
  fc1.backward(sin, d_pre, nullptr);  // the sinusoid of raw timesteps carries no gradient
}

template <class T>
MlpDenoiser<T>::MlpDenoiser(const MlpDenoiserConfig& cfg) : cfg_(cfg), emb_(cfg.time_dim) {
  if (cfg_.data_dim < 1 || cfg_.cond_dim < 0 || cfg_.time_hidden < 1)
    throw std::invalid_argument("MlpDenoiser: data_dim, time_hidden must be >= 1 and cond_dim >= 0");
  time_.fc1 = nn::Linear<T>(cfg_.time_dim, cfg_.time_hidden, "time_mlp.1");
  time_.fc2 = nn::Linear<T>(cfg_.time_hidden, cfg_.time_dim, "time_mlp.3");
  if (cfg_.traj_time) {
    traj_.fc1 = nn::Linear<T>(cfg_.time_dim, cfg_.time_hidden, "traj_time_mlp.1");
    traj_.fc2 = nn::Linear<T>(cfg_.time_hidden, cfg_.time_dim, "traj_time_mlp.3");
  }
  int in = input_dim();
  for (size_t i = 0; i < cfg_.hidden.size(); ++i) {
    if (cfg_.hidden[i] < 1) throw std::invalid_argument("MlpDenoiser: hidden sizes must be >= 1");
    layers_.emplace_back(in, cfg_.hidden[i], "mlp." + std::to_string(2 * i));
    in = cfg_.hidden[i];
  }
  layers_.emplace_back(in, cfg_.data_dim, "mlp." + std::to_string(2 * cfg_.hidden.size()));
  inputs_.resize(layers_.size());
  pre_.resize(layers_.size());
}

template <class T>
void MlpDenoiser<T>::init(Rng& rng) {
  time_.fc1.init(rng);
  time_.fc2.init(rng);
  if (cfg_.traj_time) {
    traj_.fc1.init(rng);
    traj_.fc2.init(rng);
  }
  for (nn::Linear<T>& l : layers_) l.init(rng);
}

template <class T>
nn::ParamList<T> MlpDenoiser<T>::params() {
  nn::ParamList<T> ps;
  auto add = [&ps](nn::Linear<T>& l) {
    ps.push_back(&l.weight);
    ps.push_back(&l.bias);
  };
  add(time_.fc1);
  add(time_.fc2);
  if (cfg_.traj_time) {
    add(traj_.fc1);
    add(traj_.fc2);
  }
  for (nn::Linear<T>& l : layers_) add(l);
  return ps;
}

template <class T>
void MlpDenoiser<T>::forward(const DenoiserInput<T>& in, nn::Matrix<T>& eps) {
  if (!in.x || !in.t) throw std::invalid_argument("MlpDenoiser: x and t are required");
  const Eigen::Index B = in.x->rows();
  if (in.x->cols() != cfg_.data_dim)
    throw std::invalid_argument("MlpDenoiser: x has " + std::to_string(in.x->cols()) + " columns, expected " +
                                std::to_string(cfg_.data_dim));
  if (static_cast<Eigen::Index>(in.t->size()) != B) throw std::invalid_argument("MlpDenoiser: one t per row");
  if (cfg_.cond_dim > 0 && (!in.cond || in.cond->rows() != B || in.cond->cols() != cfg_.cond_dim))
    throw std::invalid_argument("MlpDenoiser: cond must be batch x " + std::to_string(cfg_.cond_dim));
  if (cfg_.traj_time && (!in.traj_t || static_cast<Eigen::Index>(in.traj_t->size()) != B))
    throw std::invalid_argument("MlpDenoiser: one trajectory timestep per row is required");

  time_.forward(emb_, *in.t);
  if (cfg_.traj_time) traj_.forward(emb_, *in.traj_t);

  nn::Matrix<T>& h = inputs_[0];
  nn::ensure_shape(h, B, input_dim());
  Eigen::Index col = 0;
  h.middleCols(col, cfg_.data_dim) = *in.x;
  col += cfg_.data_dim;
  if (cfg_.cond_dim > 0) h.middleCols(col, cfg_.cond_dim) = *in.cond;
  col += cfg_.cond_dim;
  h.middleCols(col, cfg_.time_dim) = time_.out;
  col += cfg_.time_dim;
  if (cfg_.traj_time) h.middleCols(col, cfg_.time_dim) = traj_.out;

  const size_t L = layers_.size();
  for (size_t i = 0; i + 1 < L; ++i) {
    layers_[i].forward(inputs_[i], pre_[i]);
    nn::ReLU().forward(pre_[i], inputs_[i + 1]);
  }
  layers_[L - 1].forward(inputs_[L - 1], eps);
}

template <class T>
void MlpDenoiser<T>::backward(const nn::Matrix<T>& d_eps) {
  const size_t L = layers_.size();
  layers_[L - 1].backward(inputs_[L - 1], d_eps, &d_h_);
  for (size_t i = L - 1; i-- > 0;) {
    nn::ReLU().backward(pre_[i], inputs_[i + 1], d_h_, d_pre_);
    layers_[i].backward(inputs_[i], d_pre_, &d_h_);
  }
  // d_h_ is now d(loss)/d(input row); only the embeddings carry gradient further.
  const Eigen::Index off = cfg_.data_dim + cfg_.cond_dim;
  time_.d_out = d_h_.middleCols(off, cfg_.time_dim);
  time_.backward();
  if (cfg_.traj_time) {
    traj_.d_out = d_h_.middleCols(off + cfg_.time_dim, cfg_.time_dim);
    traj_.backward();
  }
}

template class MlpDenoiser<float>;
template class MlpDenoiser<double>;

}  // namespace tdgr::diffusion
