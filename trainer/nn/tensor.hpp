#pragma once
// Dense storage for the network code. Activations are row-major matrices with one row per sample
// (batch x features); sequence layers use batch x (channels * length), channel-major within a row.
// Layers are templates on the scalar: float32 for training, double for the gradient checks.
#include <Eigen/Core>

namespace tdgr::nn {

template <class T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class T>
using RowVector = Eigen::Matrix<T, 1, Eigen::Dynamic>;

// Resize only when the shape changes, so steady-state training reuses its buffers.
template <class M>
inline void ensure_shape(M& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}

}  // namespace tdgr::nn
