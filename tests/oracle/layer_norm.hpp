// Test oracle (tests/oracle/README.md).
#pragma once
// Layer normalisation with affine parameters (weight ones, bias zeros), mean and biased variance:
//   y = (x - mean) / sqrt(var + eps) * weight + bias
// LayerNorm: PyTorch's nn.LayerNorm(features, eps=1e-5) on batch x features, over each row.
// ChannelLayerNorm: Diffuser's helpers.LayerNorm(dim) used before its linear attention: on the sequence
// layout batch x (channels * L) it normalises over the channels at each (sample, position), with
// per-channel gain g and bias b (PyTorch shapes (1, dim, 1); named ".g" and ".b" as in Diffuser).
#include <cassert>
#include <cmath>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/nn/affine.hpp"

namespace tdgr::nn {

template <class T>
class LayerNorm {
 public:
  LayerNorm() = default;
  LayerNorm(int features, const std::string& name, double eps = 1e-5) : features_(features), eps_(eps) {
    make_affine(weight, bias, features, name);
  }

  void reset_parameters() { reset_affine(weight, bias); }
  void init(Rng& /*rng*/) { reset_parameters(); }

  // x: batch x features  ->  y: same shape
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    assert(x.cols() == features_);
    ensure_shape(y, x.rows(), x.cols());
    for (Eigen::Index b = 0; b < x.rows(); ++b) {
      const auto xs = x.row(b).array();
      const T mean = xs.mean();
      const T rstd = T(1) / std::sqrt((xs - mean).square().mean() + static_cast<T>(eps_));
      y.row(b).array() = (xs - mean) * rstd * weight.value.row(0).array() + bias.value.row(0).array();
    }
  }

  // Accumulates dweight, dbias; writes dx (skipped when dx is null). x is the forward's input.
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    assert(x.cols() == features_ && dy.rows() == x.rows() && dy.cols() == x.cols());
    if (dx) ensure_shape(*dx, x.rows(), x.cols());
    const T n = static_cast<T>(features_);
    for (Eigen::Index b = 0; b < x.rows(); ++b) {
      const auto xs = x.row(b).array();
      const auto dys = dy.row(b).array();
      const T mean = xs.mean();
      const T rstd = T(1) / std::sqrt((xs - mean).square().mean() + static_cast<T>(eps_));
      const auto xhat = (xs - mean) * rstd;
      weight.grad.row(0).array() += dys * xhat;
      bias.grad.row(0).array() += dys;
      if (!dx) continue;
      const auto dxhat = dys * weight.value.row(0).array();
      const T m1 = dxhat.sum() / n;
      const T m2 = (dxhat * xhat).sum() / n;
      dx->row(b).array() = rstd * (dxhat - m1 - xhat * m2);
    }
  }

  ParamList<T> params() { return {&weight, &bias}; }
  int features() const { return features_; }
  double eps() const { return eps_; }

  Param<T> weight, bias;

 private:
  int features_ = 1;
  double eps_ = 1e-5;
};

template <class T>
class ChannelLayerNorm {
 public:
  ChannelLayerNorm() = default;
  ChannelLayerNorm(int channels, const std::string& name, double eps = 1e-5)
      : channels_(channels), eps_(eps) {
    g.name = name + ".g";
    b.name = name + ".b";
    g.resize(1, channels);
    b.resize(1, channels);
    reset_parameters();
  }

  void reset_parameters() {
    g.value.setOnes();
    b.value.setZero();
    g.grad.setZero();
    b.grad.setZero();
  }
  void init(Rng& /*rng*/) { reset_parameters(); }

  // x: batch x (channels * L)  ->  y: same shape
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    assert(x.cols() % channels_ == 0);
    const Eigen::Index C = channels_, L = x.cols() / C;
    ensure_shape(y, x.rows(), x.cols());
    for (Eigen::Index s = 0; s < x.rows(); ++s) {
      stats(x, s, L);
      for (Eigen::Index c = 0; c < C; ++c)
        y.row(s).segment(c * L, L).array() =
            (x.row(s).segment(c * L, L).array() - mean_) * rstd_ * g.value(0, c) + b.value(0, c);
    }
  }

  // Accumulates dg, db; writes dx (skipped when dx is null). x is the forward's input.
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    assert(x.cols() % channels_ == 0 && dy.rows() == x.rows() && dy.cols() == x.cols());
    const Eigen::Index C = channels_, L = x.cols() / C;
    if (dx) ensure_shape(*dx, x.rows(), x.cols());
    for (Eigen::Index s = 0; s < x.rows(); ++s) {
      stats(x, s, L);
      s1_.setZero(L);  // per position: sum_c dxhat, sum_c dxhat * xhat
      s2_.setZero(L);
      for (Eigen::Index c = 0; c < C; ++c) {
        const auto dys = dy.row(s).segment(c * L, L).array();
        const auto xhat = (x.row(s).segment(c * L, L).array() - mean_) * rstd_;
        g.grad(0, c) += (dys * xhat).sum();
        b.grad(0, c) += dys.sum();
        s1_ += dys * g.value(0, c);
        s2_ += dys * g.value(0, c) * xhat;
      }
      if (!dx) continue;
      s1_ /= static_cast<T>(C);
      s2_ /= static_cast<T>(C);
      for (Eigen::Index c = 0; c < C; ++c) {
        const auto xhat = (x.row(s).segment(c * L, L).array() - mean_) * rstd_;
        dx->row(s).segment(c * L, L).array() =
            rstd_ * (dy.row(s).segment(c * L, L).array() * g.value(0, c) - s1_ - xhat * s2_);
      }
    }
  }

  ParamList<T> params() { return {&g, &b}; }
  int channels() const { return channels_; }
  double eps() const { return eps_; }

  Param<T> g, b;

 private:
  using Arr = Eigen::Array<T, 1, Eigen::Dynamic>;

  // Mean and 1/sqrt(biased var + eps) over the channels at each position of sample s.
  void stats(const Matrix<T>& x, Eigen::Index s, Eigen::Index L) const {
    const Eigen::Index C = channels_;
    mean_.setZero(L);
    for (Eigen::Index c = 0; c < C; ++c) mean_ += x.row(s).segment(c * L, L).array();
    mean_ /= static_cast<T>(C);
    rstd_.setZero(L);
    for (Eigen::Index c = 0; c < C; ++c) rstd_ += (x.row(s).segment(c * L, L).array() - mean_).square();
    rstd_ = (rstd_ / static_cast<T>(C) + static_cast<T>(eps_)).rsqrt();
  }

  int channels_ = 1;
  double eps_ = 1e-5;
  mutable Arr mean_, rstd_;
  Arr s1_, s2_;
};

}  // namespace tdgr::nn
