// The Learner API. Its parts, each in its own file under trainer/learner/: the SIMD kernels
// (kernels.hpp), the barrier its threads meet at (spin_barrier.hpp) and the engine that splits a step
// between the threads (engine.hpp).
#define TDGR_LEARNER_INTERNAL
#include "trainer/learner.hpp"

#include <stdexcept>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/learner/engine.hpp"

namespace tdgr {

Learner::Learner(const LearnerConfig& cfg, std::uint64_t seed) : cfg_(cfg) {
  if (static_cast<int>(cfg.hidden.size()) + 1 > kMaxMlpLayers)
    throw std::runtime_error("learner: at most " + std::to_string(kMaxMlpLayers - 1) + " hidden layers");
  if (cfg.threads < 1 || cfg.threads > 64) throw std::runtime_error("learner: threads must be in 1..64");
  if (cfg.input_dim < 1 || cfg.output_dim < 1)
    throw std::runtime_error("learner: dimensions must be positive");
  int in = cfg.input_dim;
  for (size_t i = 0; i <= cfg.hidden.size(); ++i) {
    const int out = i < cfg.hidden.size() ? cfg.hidden[i] : cfg.output_dim;
    if (out < 1) throw std::runtime_error("learner: dimensions must be positive");
    layers_.emplace_back(in, out, "fc" + std::to_string(i));
    in = out;
  }
  engine_ = std::make_unique<Engine>(cfg_);
  reset(seed);
}

Learner::~Learner() = default;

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

void Learner::enable_timing(bool on) { engine_->enable_timing(on); }
LearnerTiming Learner::timing() const { return engine_->timing(); }

float Learner::step(const nn::Matrix<float>& x, const nn::Matrix<float>& target, bool update) {
  if (x.rows() < 1 || x.cols() != cfg_.input_dim || target.rows() != x.rows() ||
      target.cols() != cfg_.output_dim)
    throw std::runtime_error("learner: a batch needs rows x " + std::to_string(cfg_.input_dim) +
                             " inputs and as many rows x " + std::to_string(cfg_.output_dim) + " targets");
  // Pointers are taken on every step: a checkpoint restore may have replaced any of these tensors.
  std::vector<LayerRef>& refs = engine_->refs();
  std::vector<nn::Matrix<float>>& m = adam_.first_moments();
  std::vector<nn::Matrix<float>>& v = adam_.second_moments();
  for (size_t l = 0; l < layers_.size(); ++l) {
    nn::Linear<float>& layer = layers_[l];
    LayerRef& r = refs[l];
    r.in = layer.in();
    r.out = layer.out();
    r.w = layer.weight.value.data();
    r.b = layer.bias.value.data();
    r.gw = layer.weight.grad.data();
    r.gb = layer.bias.grad.data();
    r.mw = m[2 * l].data();
    r.vw = v[2 * l].data();
    r.mb = m[2 * l + 1].data();
    r.vb = v[2 * l + 1].data();
  }
  if (!update) return engine_->train(x, target, nullptr);
  const nn::AdamKernel<float> kernel(adam_.begin_step());
  return engine_->train(x, target, &kernel);
}

float Learner::train_step(const nn::Matrix<float>& x, const nn::Matrix<float>& target) {
  return step(x, target, true);
}

float Learner::compute_gradients(const nn::Matrix<float>& x, const nn::Matrix<float>& target) {
  return step(x, target, false);
}

void Learner::predict(const nn::Matrix<float>& x, nn::Matrix<float>& y) {
  nn::ensure_shape(y, x.rows(), cfg_.output_dim);
  predict_rows(x, 0, x.rows(), y);
}

void Learner::predict_rows(const nn::Matrix<float>& x, Eigen::Index first, Eigen::Index count,
                           nn::Matrix<float>& y) {
  if (x.cols() != cfg_.input_dim)
    throw std::runtime_error("learner: predict needs " + std::to_string(cfg_.input_dim) + " inputs per row");
  if (first < 0 || count < 0 || first + count > x.rows() || y.rows() != x.rows() ||
      y.cols() != cfg_.output_dim)
    throw std::logic_error("learner: predict_rows: rows out of range or y not shaped like x's outputs");
  std::vector<LayerRef>& refs = engine_->refs();
  for (size_t l = 0; l < layers_.size(); ++l) {
    refs[l].in = layers_[l].in();
    refs[l].out = layers_[l].out();
    refs[l].w = layers_[l].weight.value.data();
    refs[l].b = layers_[l].bias.value.data();
  }
  if (count > 0) engine_->predict_rows(x, first, count, y);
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
