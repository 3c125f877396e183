#pragma once
// Adam with bias correction, written as PyTorch's torch.optim.Adam (no weight decay, no amsgrad):
//   m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
//
// The update is one pass per tensor over raw pointers (p, g, m, v read once; p, m, v written once), in
// Eigen packets with the ragged end of a tensor padded through the same packet code, so that every
// element gets the same arithmetic wherever it lies. AdamKernel is that per-element update on its own,
// for callers that apply Adam as soon as a gradient tile is computed (the learner's fused backward).
#include <cmath>
#include <cstring>
#include <vector>

#include "trainer/nn/param.hpp"
#include "trainer/nn/team_product.hpp"
#include "trainer/thread_team.hpp"

namespace tdgr::nn {

struct AdamConfig {
  double lr = 1e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

// The scalars of one step t: b1, b2, 1-b1, 1-b2, lr / (1 - b1^t), 1 / sqrt(1 - b2^t), eps.
template <class T>
struct AdamStep {
  T b1, b2, one_minus_b1, one_minus_b2, step_size, inv_sqrt_bc2, eps;
};

template <class T>
class AdamKernel {
 public:
  using Packet = typename Eigen::internal::packet_traits<T>::type;
  static constexpr int kWidth = static_cast<int>(sizeof(Packet) / sizeof(T));

  explicit AdamKernel(const AdamStep<T>& s)
      : b1_(pset(s.b1)),
        b2_(pset(s.b2)),
        c1_(pset(s.one_minus_b1)),
        c2_(pset(s.one_minus_b2)),
        step_(pset(s.step_size)),
        inv_bc2_(pset(s.inv_sqrt_bc2)),
        eps_(pset(s.eps)) {}

  // kWidth elements at p, m, v with gradient g.
  EIGEN_ALWAYS_INLINE void apply(const Packet& g, T* p, T* m, T* v) const {
    update(g, p, m, v, b1_, b2_, c1_, c2_, step_, inv_bc2_, eps_);
  }
  // The first n < kWidth elements, through the same packet arithmetic.
  void apply_partial(const Packet& g, T* p, T* m, T* v, int n) const {
    alignas(64) T tp[kWidth] = {}, tm[kWidth] = {}, tv[kWidth] = {};
    const size_t bytes = sizeof(T) * static_cast<size_t>(n);
    std::memcpy(tp, p, bytes);
    std::memcpy(tm, m, bytes);
    std::memcpy(tv, v, bytes);
    apply(g, tp, tm, tv);
    std::memcpy(p, tp, bytes);
    std::memcpy(m, tm, bytes);
    std::memcpy(v, tv, bytes);
  }
  // n elements with gradient g[0..n).
  void run(T* p, const T* g, T* m, T* v, Eigen::Index n) const {
    // The constants as locals, so that they stay in registers across the stores.
    const Packet b1 = b1_, b2 = b2_, c1 = c1_, c2 = c2_, step = step_, inv_bc2 = inv_bc2_, eps = eps_;
    Eigen::Index i = 0;
    for (; i + kWidth <= n; i += kWidth)
      update(Eigen::internal::ploadu<Packet>(g + i), p + i, m + i, v + i, b1, b2, c1, c2, step, inv_bc2, eps);
    if (i < n) {
      alignas(64) T tg[kWidth] = {};
      std::memcpy(tg, g + i, sizeof(T) * static_cast<size_t>(n - i));
      apply_partial(Eigen::internal::ploadu<Packet>(tg), p + i, m + i, v + i, static_cast<int>(n - i));
    }
  }

 private:
  static EIGEN_ALWAYS_INLINE void update(const Packet& g, T* p, T* m, T* v, const Packet& b1,
                                         const Packet& b2, const Packet& c1, const Packet& c2,
                                         const Packet& step, const Packet& inv_bc2, const Packet& eps) {
    using namespace Eigen::internal;
    // Multiply-adds written out, so that no compiler contracts them differently in different places.
    const Packet mi = pmadd(b1, ploadu<Packet>(m), pmul(c1, g));
    const Packet vi = pmadd(b2, ploadu<Packet>(v), pmul(pmul(c2, g), g));
    pstoreu(m, mi);
    pstoreu(v, vi);
    pstoreu(p, psub(ploadu<Packet>(p), pdiv(pmul(step, mi), pmadd(psqrt(vi), inv_bc2, eps))));
  }
  static Packet pset(T x) { return Eigen::internal::pset1<Packet>(x); }
  Packet b1_, b2_, c1_, c2_, step_, inv_bc2_, eps_;
};

template <class T>
class Adam {
 public:
  Adam() = default;
  Adam(ParamList<T> params, AdamConfig cfg) : params_(std::move(params)), cfg_(cfg) {
    for (Param<T>* p : params_) {
      total_ += p->value.size();
      m_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
      v_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
    }
  }

  // Applies the accumulated gradients (the caller zeroes them before the next backward). With `team` and
  // enough parameters (TeamTuning), the tensors are shared out (one worker each; the same arithmetic
  // whichever runs it).
  void step(ThreadTeam* team = nullptr) {
    const AdamKernel<T> kernel(begin_step());
    if (total_ < team_tuning().min_optimizer_elements) team = nullptr;
    team_run(team, static_cast<int>(params_.size()), [&](int i) {
      kernel.run(params_[i]->value.data(), params_[i]->grad.data(), m_[i].data(), v_[i].data(),
                 params_[i]->value.size());
    });
  }

  // Counts one more step and returns its scalars; the caller then updates every tensor once with
  // AdamKernel (on first_moments()[i], second_moments()[i]), as step() does.
  AdamStep<T> begin_step() {
    ++t_;
    const double t = static_cast<double>(t_);
    AdamStep<T> s;
    s.b1 = static_cast<T>(cfg_.beta1);
    s.b2 = static_cast<T>(cfg_.beta2);
    s.one_minus_b1 = T(1) - s.b1;
    s.one_minus_b2 = T(1) - s.b2;
    s.step_size = static_cast<T>(cfg_.lr / (1.0 - std::pow(cfg_.beta1, t)));
    s.inv_sqrt_bc2 = static_cast<T>(1.0 / std::sqrt(1.0 - std::pow(cfg_.beta2, t)));
    s.eps = static_cast<T>(cfg_.eps);
    return s;
  }

  long long steps() const { return t_; }
  void set_steps(long long t) { t_ = t; }
  std::vector<Matrix<T>>& first_moments() { return m_; }
  std::vector<Matrix<T>>& second_moments() { return v_; }
  const ParamList<T>& params() const { return params_; }
  double lr() const { return cfg_.lr; }
  // The step size of the steps that follow (a schedule sets it before each step).
  void set_lr(double lr) { cfg_.lr = lr; }

 private:
  ParamList<T> params_;
  Eigen::Index total_ = 0;  // parameters in params_
  AdamConfig cfg_;
  std::vector<Matrix<T>> m_, v_;
  long long t_ = 0;
};

}  // namespace tdgr::nn
