// Test oracle (tests/oracle/README.md).
#pragma once
// PyTorch's nn.Conv1d (dilation 1, groups 1, zero padding, with bias) on the sequence layout: the input
// is batch x (in_ch * L), channel-major within a row; the output is batch x (out_ch * L_out) with
// L_out = (L + 2 padding - kernel) / stride + 1 (floor). The length L is read from the input's width
// at every call, so one layer serves any length.
// The weight is PyTorch's (out, in, k) tensor flattened row-major: (out_ch x in_ch * kernel), element
// (o, c * kernel + j). Computed as im2col into a member buffer and one GEMM for the whole batch.
#include <cassert>
#include <stdexcept>
#include <string>

#include "trainer/nn/conv_geometry.hpp"

namespace tdgr::nn {

namespace detail {

// src: batch x (C * L) (sequence layout)  ->  dst: C x (batch * L), dst(c, b * L + l) = src(b, c * L + l).
template <class T>
void seq_to_channel_major(const Matrix<T>& src, Eigen::Index C, Eigen::Index L, Matrix<T>& dst) {
  const Eigen::Index B = src.rows();
  ensure_shape(dst, C, B * L);
  for (Eigen::Index c = 0; c < C; ++c)
    for (Eigen::Index b = 0; b < B; ++b) dst.row(c).segment(b * L, L) = src.row(b).segment(c * L, L);
}

// The inverse of seq_to_channel_major: src: C x (batch * L)  ->  dst: batch x (C * L).
template <class T>
void channel_major_to_seq(const Matrix<T>& src, Eigen::Index B, Eigen::Index L, Matrix<T>& dst) {
  const Eigen::Index C = src.rows();
  ensure_shape(dst, B, C * L);
  for (Eigen::Index b = 0; b < B; ++b)
    for (Eigen::Index c = 0; c < C; ++c) dst.row(b).segment(c * L, L) = src.row(c).segment(b * L, L);
}

// Sliding windows of a strided, zero-padded 1-D correlation. src: batch x (C * L_src); for n window
// positions, col: (C * k) x (batch * n) with col(c * k + j, b * n + l) = src(b, c * L_src + l * s - p + j),
// or 0 where that index falls in the padding.
template <class T>
void im2col(const Matrix<T>& src, Eigen::Index C, Eigen::Index L_src, int k, int s, int p, Eigen::Index n,
            Matrix<T>& col) {
  const Eigen::Index B = src.rows();
  ensure_shape(col, C * k, B * n);
  for (Eigen::Index c = 0; c < C; ++c)
    for (int j = 0; j < k; ++j) {
      T* dst = col.row(c * k + j).data();
      for (Eigen::Index b = 0; b < B; ++b) {
        const T* row = src.data() + b * src.cols() + c * L_src;
        T* out = dst + b * n;
        for (Eigen::Index l = 0; l < n; ++l) {
          const Eigen::Index pos = l * s - p + j;
          out[l] = (pos >= 0 && pos < L_src) ? row[pos] : T(0);
        }
      }
    }
}

// The adjoint of im2col: dst(b, c * L_dst + l * s - p + j) += col(c * k + j, b * n + l) for every index
// inside [0, L_dst). dst must already have its shape (batch x C * L_dst).
template <class T>
void col2im_add(const Matrix<T>& col, Eigen::Index C, Eigen::Index L_dst, int k, int s, int p, Eigen::Index n,
                Matrix<T>& dst) {
  const Eigen::Index B = dst.rows();
  for (Eigen::Index c = 0; c < C; ++c)
    for (int j = 0; j < k; ++j) {
      const T* src = col.row(c * k + j).data();
      for (Eigen::Index b = 0; b < B; ++b) {
        T* row = dst.data() + b * dst.cols() + c * L_dst;
        const T* in = src + b * n;
        for (Eigen::Index l = 0; l < n; ++l) {
          const Eigen::Index pos = l * s - p + j;
          if (pos >= 0 && pos < L_dst) row[pos] += in[l];
        }
      }
    }
}

}  // namespace detail

template <class T>
class Conv1d : public ConvGeometry {
 public:
  Conv1d() = default;
  Conv1d(int in_ch, int out_ch, int kernel, const std::string& name, int stride = 1, int padding = 0)
      : ConvGeometry(ConvKind::Forward, in_ch, out_ch, kernel, name, stride, padding) {
    shape_params(weight, bias, name);
  }
  void init(Rng& rng) { init_params(weight, bias, rng); }

  // L_out = (L + 2p - k) / s + 1, as PyTorch (floor division; requires L + 2p >= k).
  int out_length(int L) const { return (L + 2 * p_ - k_) / s_ + 1; }
  int in_length(const Matrix<T>& x) const {
    assert(x.cols() % in_ == 0);
    return static_cast<int>(x.cols() / in_);
  }

  // x: batch x (in_ch * L)  ->  y: batch x (out_ch * L_out)
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    const Eigen::Index B = x.rows();
    const int L = in_length(x);
    assert(L + 2 * p_ >= k_);
    const int Lo = out_length(L);
    detail::im2col(x, in_, L, k_, s_, p_, Lo, col_);
    ensure_shape(ybuf_, out_, B * Lo);
    ybuf_.noalias() = weight.value * col_;
    ensure_shape(y, B, static_cast<Eigen::Index>(out_) * Lo);
    for (Eigen::Index b = 0; b < B; ++b)
      for (Eigen::Index o = 0; o < out_; ++o)
        y.row(b).segment(o * Lo, Lo).array() = ybuf_.row(o).segment(b * Lo, Lo).array() + bias.value(0, o);
  }

  // Accumulates dW, db; writes dx (skipped when dx is null). x is the forward's input.
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    const Eigen::Index B = x.rows();
    const int L = in_length(x);
    const int Lo = out_length(L);
    assert(dy.rows() == B && dy.cols() == static_cast<Eigen::Index>(out_) * Lo);
    detail::seq_to_channel_major(dy, out_, Lo, dybuf_);
    detail::im2col(x, in_, L, k_, s_, p_, Lo, col_);
    weight.grad.noalias() += dybuf_ * col_.transpose();
    bias.grad.row(0) += dybuf_.rowwise().sum().transpose();
    if (dx) {
      ensure_shape(dcol_, static_cast<Eigen::Index>(in_) * k_, B * Lo);
      dcol_.noalias() = weight.value.transpose() * dybuf_;
      ensure_shape(*dx, B, static_cast<Eigen::Index>(in_) * L);
      dx->setZero();
      detail::col2im_add(dcol_, in_, L, k_, s_, p_, Lo, *dx);
    }
  }

  ParamList<T> params() { return {&weight, &bias}; }

  Param<T> weight, bias;

 private:
  mutable Matrix<T> col_, ybuf_;  // (in*k) x (B*L_out), out x (B*L_out)
  Matrix<T> dybuf_, dcol_;
};

}  // namespace tdgr::nn
