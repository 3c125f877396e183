#pragma once
// PyTorch's nn.BatchNorm1d(features, eps=1e-5, momentum=0.1, affine=True, track_running_stats=True) on
// batch x features input.
// Training mode: normalise with the batch mean and biased variance, then update the running statistics
//   running_mean = (1 - momentum) running_mean + momentum * mean
//   running_var  = (1 - momentum) running_var  + momentum * var * n / (n - 1)   (unbiased)
// Eval mode: normalise with running_mean / running_var (the output is then affine in x).
// y = (x - mean) / sqrt(var + eps) * weight + bias, weight ones, bias zeros; running_mean zeros,
// running_var ones. Running statistics are plain buffers (not Params, so no gradient and no optimiser),
// public for checkpoints together with num_batches_tracked. The reference GAN constructs it with eps 0.8.
#include <cassert>
#include <cmath>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/nn/affine.hpp"

namespace tdgr::nn {

template <class T>
class BatchNorm1d {
 public:
  BatchNorm1d() = default;
  BatchNorm1d(int features, const std::string& name, double eps = 1e-5, double momentum = 0.1)
      : features_(features), eps_(eps), momentum_(momentum), name_(name) {
    make_affine(weight, bias, features, name);
    reset_running_stats();
  }

  void reset_running_stats() {
    running_mean.setZero(1, features_);
    running_var.setOnes(1, features_);
    num_batches_tracked = 0;
  }
  void reset_parameters() {
    reset_running_stats();
    reset_affine(weight, bias);
  }
  void init(Rng& /*rng*/) { reset_parameters(); }

  void train(bool on = true) { training_ = on; }
  void eval() { training_ = false; }
  bool training() const { return training_; }

  // x: batch x features -> y: same shape. In training mode this updates the running statistics
  // (PyTorch requires more than one sample per feature there; so does this).
  void forward(const Matrix<T>& x, Matrix<T>& y) {
    assert(x.cols() == features_);
    ensure_shape(y, x.rows(), x.cols());
    if (training_) {
      assert(x.rows() > 1);
      batch_stats(x);
      const T m = static_cast<T>(momentum_);
      const T unbias = static_cast<T>(x.rows()) / static_cast<T>(x.rows() - 1);
      running_mean.row(0) = (T(1) - m) * running_mean.row(0) + m * mean_;
      running_var.row(0) = (T(1) - m) * running_var.row(0) + (m * unbias) * var_;
      ++num_batches_tracked;
    } else {
      mean_ = running_mean.row(0);
      var_ = running_var.row(0);
    }
    scale_ = weight.value.row(0).array() / (var_.array() + static_cast<T>(eps_)).sqrt();
    y = ((x.rowwise() - mean_).array().rowwise() * scale_.array()).matrix();
    y.rowwise() += bias.value.row(0);
  }

  // Accumulates dweight, dbias; writes dx (skipped when dx is null). x is the forward's input, and the
  // mode must be the one the forward ran in (training: batch statistics, recomputed from x).
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    assert(x.cols() == features_ && dy.rows() == x.rows() && dy.cols() == x.cols());
    if (training_) {
      batch_stats(x);
    } else {
      mean_ = running_mean.row(0);
      var_ = running_var.row(0);
    }
    rstd_ = (var_.array() + static_cast<T>(eps_)).rsqrt().matrix();
    ensure_shape(xhat_, x.rows(), x.cols());
    xhat_ = ((x.rowwise() - mean_).array().rowwise() * rstd_.array()).matrix();
    weight.grad.row(0) += (dy.array() * xhat_.array()).matrix().colwise().sum();
    bias.grad.row(0) += dy.colwise().sum();
    if (!dx) return;
    ensure_shape(*dx, x.rows(), x.cols());
    scale_ = weight.value.row(0).array() * rstd_.array();
    if (!training_) {
      *dx = (dy.array().rowwise() * scale_.array()).matrix();
      return;
    }
    // dx = weight * rstd * (dy - mean_b(dy) - xhat * mean_b(dy * xhat))
    const T inv_n = T(1) / static_cast<T>(x.rows());
    m1_ = dy.colwise().sum() * inv_n;
    m2_ = (dy.array() * xhat_.array()).matrix().colwise().sum() * inv_n;
    *dx = (((dy.rowwise() - m1_).array() - xhat_.array().rowwise() * m2_.array()).rowwise() * scale_.array())
              .matrix();
  }

  ParamList<T> params() { return {&weight, &bias}; }
  int features() const { return features_; }
  double eps() const { return eps_; }
  double momentum() const { return momentum_; }
  const std::string& name() const { return name_; }  // running stats: name + ".running_mean" etc.

  Param<T> weight, bias;
  Matrix<T> running_mean, running_var;  // 1 x features
  long long num_batches_tracked = 0;

 private:
  // Batch mean and biased variance of every column of x.
  void batch_stats(const Matrix<T>& x) {
    mean_ = x.colwise().mean();
    var_ = (x.rowwise() - mean_).array().square().matrix().colwise().mean();
  }

  int features_ = 1;
  double eps_ = 1e-5, momentum_ = 0.1;
  std::string name_;
  bool training_ = true;
  RowVector<T> mean_, var_, rstd_, scale_, m1_, m2_;
  Matrix<T> xhat_;
};

}  // namespace tdgr::nn
