#include "trainer/learner.hpp"

#include <stdexcept>
#include <string>

#include "runtime/rng.hpp"
#include "trainer/nn/losses.hpp"

namespace tdgr {

Learner::Learner(const LearnerConfig& cfg, std::uint64_t seed) : cfg_(cfg) {
  if (static_cast<int>(cfg.hidden.size()) + 1 > kMaxMlpLayers)
    throw std::runtime_error("learner: at most " + std::to_string(kMaxMlpLayers - 1) + " hidden layers");
  int in = cfg.input_dim;
  for (size_t i = 0; i <= cfg.hidden.size(); ++i) {
    const int out = i < cfg.hidden.size() ? cfg.hidden[i] : cfg.output_dim;
    layers_.emplace_back(in, out, "fc" + std::to_string(i));
    in = out;
  }
  z_.resize(layers_.size());
  h_.resize(layers_.size());
  dh_.resize(layers_.size());
  reset(seed);
}

void Learner::reset(std::uint64_t seed) {
  Rng rng(derive_seed(seed, "learner/init"));
  for (auto& l : layers_) l.init(rng);
  adam_ = nn::Adam<float>(params(), nn::AdamConfig{cfg_.lr, 0.9, 0.999, 1e-8});
}

nn::ParamList<float> Learner::params() {
  nn::ParamList<float> ps;
  for (auto& l : layers_)
    for (auto* p : l.params()) ps.push_back(p);
  return ps;
}

long long Learner::num_params() { return nn::count_params(params()); }

void Learner::forward(const nn::Matrix<float>& x) {
  const size_t n = layers_.size();
  for (size_t l = 0; l < n; ++l) {
    const nn::Matrix<float>& in = l == 0 ? x : h_[l - 1];
    layers_[l].forward(in, z_[l]);
    if (l + 1 < n) relu_.forward(z_[l], h_[l]);
  }
}

void Learner::predict(const nn::Matrix<float>& x, nn::Matrix<float>& y) {
  forward(x);
  y = z_.back();
}

float Learner::train_step(const nn::Matrix<float>& x, const nn::Matrix<float>& target) {
  forward(x);
  const size_t n = layers_.size();
  nn::zero_grads(params());
  const float loss = nn::mse_loss(z_[n - 1], target, &dz_);
  for (size_t l = n; l-- > 0;) {
    if (l + 1 < n) relu_.backward(z_[l], h_[l], dh_[l], dz_);
    layers_[l].backward(l == 0 ? x : h_[l - 1], dz_, l > 0 ? &dh_[l - 1] : nullptr);
  }
  adam_.step();
  return loss;
}

MlpView Learner::view() const {
  MlpView v;
  v.num_layers = static_cast<int>(layers_.size());
  for (size_t i = 0; i < layers_.size(); ++i) {
    DenseLayerView& d = v.layers[i];
    d.in = layers_[i].in();
    d.out = layers_[i].out();
    d.weight = layers_[i].weight.value.data();
    d.bias = layers_[i].bias.value.data();
    d.activation = i + 1 < layers_.size() ? Activation::relu : Activation::none;
  }
  return v;
}

}  // namespace tdgr
