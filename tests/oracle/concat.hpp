// Test oracle (tests/oracle/README.md).
#pragma once
// Concatenation along the feature axis and the split of its gradient.
// concat_cols: batch x a, batch x b -> batch x (a + b) (torch.cat(dim=1) on 2-D tensors).
// concat_channels: sequence layout batch x (C1 * L), batch x (C2 * L) -> batch x ((C1 + C2) * L), as
// torch.cat((x, skip), dim=1) on (batch, C, L) tensors in Diffuser's U-net. With the channel-major row
// layout, channel c of the second input lands at column (C1 + c) * L + l = C1 * L + (c * L + l), so the
// channel concat is exactly the column concat; the functions check the length and name the intent.
// The splits overwrite da and db (either may be null when that input needs no gradient).
#include <cassert>

#include "trainer/nn/tensor.hpp"

namespace tdgr::nn {

namespace detail {
template <class T>
struct nondeduced {
  using type = T;
};
}  // namespace detail

// Gradient outputs of the splits: T is deduced from dy alone, so nullptr may be passed for either.
template <class T>
using GradOut = typename detail::nondeduced<Matrix<T>>::type*;

template <class T>
void concat_cols(const Matrix<T>& a, const Matrix<T>& b, Matrix<T>& y) {
  assert(a.rows() == b.rows());
  ensure_shape(y, a.rows(), a.cols() + b.cols());
  y.leftCols(a.cols()) = a;
  y.rightCols(b.cols()) = b;
}

// dy: batch x (a_cols + b_cols) -> da: batch x a_cols, db: batch x b_cols
template <class T>
void split_cols(const Matrix<T>& dy, Eigen::Index a_cols, GradOut<T> da, GradOut<T> db) {
  assert(a_cols >= 0 && a_cols <= dy.cols());
  if (da) {
    ensure_shape(*da, dy.rows(), a_cols);
    *da = dy.leftCols(a_cols);
  }
  if (db) {
    ensure_shape(*db, dy.rows(), dy.cols() - a_cols);
    *db = dy.rightCols(dy.cols() - a_cols);
  }
}

// a: batch x (C1 * length), b: batch x (C2 * length) -> y: batch x ((C1 + C2) * length)
template <class T>
void concat_channels(const Matrix<T>& a, const Matrix<T>& b, Eigen::Index length, Matrix<T>& y) {
  assert(length > 0 && a.cols() % length == 0 && b.cols() % length == 0);
  (void)length;
  concat_cols(a, b, y);
}

// dy: batch x ((C1 + C2) * length) -> da: batch x (C1 * length), db: batch x (C2 * length)
template <class T>
void split_channels(const Matrix<T>& dy, Eigen::Index c1, Eigen::Index length, GradOut<T> da, GradOut<T> db) {
  assert(length > 0 && dy.cols() % length == 0 && c1 * length <= dy.cols());
  split_cols(dy, c1 * length, da, db);
}

}  // namespace tdgr::nn
