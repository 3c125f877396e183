#pragma once
// Exponential moving average of a model's parameters, as Diffuser's Trainer (used by t-DGR):
//   after optimiser step `step` (the counter before it is incremented, starting at 0):
//     if step % update_every == 0:  step < start_step ? shadow = params : shadow = d shadow + (1-d) params
// with decay d = 0.995, update_every = 10, start_step = 2000. Replay is sampled from the shadow: swap()
// exchanges shadow and live values in place (swap again to restore), copy_to() writes the shadow into
// another model with the same parameter shapes (e.g. a clone used only for sampling).
#include <stdexcept>
#include <utility>
#include <vector>

#include "trainer/nn/param.hpp"

namespace tdgr::diffusion {

struct EmaConfig {
  double decay = 0.995;
  long long update_every = 10;
  long long start_step = 2000;
};

template <class T>
class Ema {
 public:
  Ema() = default;
  Ema(nn::ParamList<T> params, EmaConfig cfg = {}) : params_(std::move(params)), cfg_(cfg) {
    if (cfg_.update_every < 1) throw std::invalid_argument("Ema: update_every must be >= 1");
    for (const nn::Param<T>* p : params_) shadow_.push_back(p->value);
  }

  // Call once after every optimiser step with that step's index (0, 1, 2, ...).
  void update(long long step) {
    if (step % cfg_.update_every != 0) return;
    if (step < cfg_.start_step) {
      copy_from_params();
      return;
    }
    const T d = static_cast<T>(cfg_.decay), w = static_cast<T>(1.0 - cfg_.decay);
    for (size_t i = 0; i < params_.size(); ++i) shadow_[i] = d * shadow_[i] + w * params_[i]->value;
  }

  void copy_from_params() {
    for (size_t i = 0; i < params_.size(); ++i) shadow_[i] = params_[i]->value;
  }

  // Exchanges the shadow and the live parameter values (call twice to restore).
  void swap() {
    for (size_t i = 0; i < params_.size(); ++i) params_[i]->value.swap(shadow_[i]);
  }

  // Writes the shadow into `dst` (same order and shapes as the tracked parameters).
  void copy_to(const nn::ParamList<T>& dst) const {
    if (dst.size() != shadow_.size()) throw std::invalid_argument("Ema::copy_to: parameter count differs");
    for (size_t i = 0; i < shadow_.size(); ++i) {
      if (dst[i]->value.rows() != shadow_[i].rows() || dst[i]->value.cols() != shadow_[i].cols())
        throw std::invalid_argument("Ema::copy_to: shape of " + dst[i]->name + " differs");
      dst[i]->value = shadow_[i];
    }
  }

  std::vector<nn::Matrix<T>>& shadow() { return shadow_; }  // for checkpoints
  const std::vector<nn::Matrix<T>>& shadow() const { return shadow_; }
  const EmaConfig& config() const { return cfg_; }

 private:
  nn::ParamList<T> params_;
  EmaConfig cfg_;
  std::vector<nn::Matrix<T>> shadow_;
};

}  // namespace tdgr::diffusion
