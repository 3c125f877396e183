#pragma once
// Losses return the mean over every element (PyTorch's reduction='mean') and its gradient.
#include "trainer/nn/tensor.hpp"

namespace tdgr::nn {

template <class T>
T mse_loss(const Matrix<T>& pred, const Matrix<T>& target, Matrix<T>* dpred) {
  const T n = static_cast<T>(pred.size());
  if (dpred) {
    ensure_shape(*dpred, pred.rows(), pred.cols());
    *dpred = (pred - target) * (T(2) / n);
  }
  return (pred - target).squaredNorm() / n;
}

// PyTorch's F.l1_loss (reduction='mean'): mean |pred - target|. The gradient is sign(pred - target) / n,
// with 0 where pred == target (PyTorch's sign convention at the kink).
template <class T>
T l1_loss(const Matrix<T>& pred, const Matrix<T>& target, Matrix<T>* dpred) {
  const T n = static_cast<T>(pred.size());
  if (dpred) {
    ensure_shape(*dpred, pred.rows(), pred.cols());
    *dpred = ((pred - target).array().sign() * (T(1) / n)).matrix();
  }
  return (pred - target).cwiseAbs().sum() / n;
}

}  // namespace tdgr::nn
