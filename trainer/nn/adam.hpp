#pragma once
// Adam with bias correction, written as PyTorch's torch.optim.Adam (no weight decay, no amsgrad):
//   m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
#include <cmath>
#include <vector>

#include "trainer/nn/param.hpp"

namespace tdgr::nn {

struct AdamConfig {
  double lr = 1e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

template <class T>
class Adam {
 public:
  Adam() = default;
  Adam(ParamList<T> params, AdamConfig cfg) : params_(std::move(params)), cfg_(cfg) {
    for (Param<T>* p : params_) {
      m_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
      v_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
    }
  }

  // Applies the accumulated gradients (the caller zeroes them before the next backward).
  void step() {
    ++t_;
    const T b1 = static_cast<T>(cfg_.beta1), b2 = static_cast<T>(cfg_.beta2);
    const T step_size = static_cast<T>(cfg_.lr / (1.0 - std::pow(cfg_.beta1, static_cast<double>(t_))));
    const T inv_sqrt_bc2 = static_cast<T>(1.0 / std::sqrt(1.0 - std::pow(cfg_.beta2, static_cast<double>(t_))));
    const T eps = static_cast<T>(cfg_.eps);
    for (size_t i = 0; i < params_.size(); ++i) {
      auto g = params_[i]->grad.array();
      auto m = m_[i].array();
      auto v = v_[i].array();
      m = b1 * m + (T(1) - b1) * g;
      v = b2 * v + (T(1) - b2) * g.square();
      params_[i]->value.array() -= step_size * m / (v.sqrt() * inv_sqrt_bc2 + eps);
    }
  }

  long long steps() const { return t_; }
  void set_steps(long long t) { t_ = t; }
  std::vector<Matrix<T>>& first_moments() { return m_; }
  std::vector<Matrix<T>>& second_moments() { return v_; }
  const ParamList<T>& params() const { return params_; }
  double lr() const { return cfg_.lr; }

 private:
  ParamList<T> params_;
  AdamConfig cfg_;
  std::vector<Matrix<T>> m_, v_;
  long long t_ = 0;
};

}  // namespace tdgr::nn
