#pragma once
// Element-wise activations. forward(x, y); backward(x, y, dy, dx) with the forward's input and output.
#include <algorithm>
#include <cmath>

#include "trainer/nn/tensor.hpp"

namespace tdgr::nn {

struct ReLU {
  template <class T>
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    ensure_shape(y, x.rows(), x.cols());
    y = x.cwiseMax(T(0));
  }
  template <class T>
  void backward(const Matrix<T>& x, const Matrix<T>& /*y*/, const Matrix<T>& dy, Matrix<T>& dx) const {
    ensure_shape(dx, x.rows(), x.cols());
    dx = (x.array() > T(0)).select(dy, T(0));
  }
};

// PyTorch's nn.LeakyReLU: y = x for x > 0, slope * x otherwise (default slope 0.01).
struct LeakyReLU {
  double slope = 0.01;
  LeakyReLU() = default;
  explicit LeakyReLU(double negative_slope) : slope(negative_slope) {}

  template <class T>
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    ensure_shape(y, x.rows(), x.cols());
    y = (x.array() > T(0)).select(x, x * static_cast<T>(slope));
  }
  template <class T>
  void backward(const Matrix<T>& x, const Matrix<T>& /*y*/, const Matrix<T>& dy, Matrix<T>& dx) const {
    ensure_shape(dx, x.rows(), x.cols());
    dx = (x.array() > T(0)).select(dy, dy * static_cast<T>(slope));
  }
};

// PyTorch's nn.Tanh. The backward uses the forward's output: dx = dy * (1 - y^2).
struct Tanh {
  template <class T>
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    ensure_shape(y, x.rows(), x.cols());
    y = x.array().tanh().matrix();
  }
  template <class T>
  void backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy, Matrix<T>& dx) const {
    ensure_shape(dx, x.rows(), x.cols());
    dx = (dy.array() * (T(1) - y.array().square())).matrix();
  }
};

// PyTorch's nn.Mish: y = x * tanh(softplus(x)), softplus(x) = log(1 + e^x) evaluated stably as
// max(x, 0) + log1p(e^-|x|) (no overflow for large x, no loss of precision for very negative x).
// dy/dx = tanh(sp) + x * (1 - tanh(sp)^2) * sigmoid(x), with sigmoid(x) = 1 - e^-sp = -expm1(-sp).
struct Mish {
  template <class T>
  static T softplus(T x) {
    return std::max(x, T(0)) + std::log1p(std::exp(-std::fabs(x)));
  }

  template <class T>
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    ensure_shape(y, x.rows(), x.cols());
    const T* xs = x.data();
    T* ys = y.data();
    for (Eigen::Index i = 0; i < x.size(); ++i) ys[i] = xs[i] * std::tanh(softplus(xs[i]));
  }
  template <class T>
  void backward(const Matrix<T>& x, const Matrix<T>& /*y*/, const Matrix<T>& dy, Matrix<T>& dx) const {
    ensure_shape(dx, x.rows(), x.cols());
    const T* xs = x.data();
    const T* dys = dy.data();
    T* dxs = dx.data();
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const T sp = softplus(xs[i]);
      const T th = std::tanh(sp);
      const T sig = -std::expm1(-sp);
      dxs[i] = dys[i] * (th + xs[i] * (T(1) - th * th) * sig);
    }
  }
};

}  // namespace tdgr::nn
