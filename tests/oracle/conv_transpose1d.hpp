// Test oracle (tests/oracle/README.md).
#pragma once
// PyTorch's nn.ConvTranspose1d (dilation 1, groups 1, output_padding 0, with bias) on the sequence
// layout: batch x (in_ch * L)  ->  batch x (out_ch * L_out), L_out = (L - 1) stride - 2 padding + kernel.
// Diffuser's Upsample1d is kernel 4, stride 2, padding 1, which doubles the length.
// The weight is PyTorch's (in, out, k) tensor flattened row-major: (in_ch x out_ch * kernel), element
// (c, o * kernel + j); input position l feeds output position l * stride - padding + j.
// It is the adjoint of Conv1d(out_ch -> in_ch) with the same weight storage and geometry.
#include <cassert>
#include <stdexcept>
#include <string>

#include "oracle/conv1d.hpp"

namespace tdgr::nn {

template <class T>
class ConvTranspose1d : public ConvGeometry {
 public:
  ConvTranspose1d() = default;
  ConvTranspose1d(int in_ch, int out_ch, int kernel, const std::string& name, int stride = 1, int padding = 0)
      : ConvGeometry(ConvKind::Transposed, in_ch, out_ch, kernel, name, stride, padding) {
    shape_params(weight, bias, name);
  }
  void init(Rng& rng) { init_params(weight, bias, rng); }

  // L_out = (L - 1) s - 2p + k, as PyTorch with output_padding 0 (must be >= 1).
  int out_length(int L) const { return (L - 1) * s_ - 2 * p_ + k_; }
  int in_length(const Matrix<T>& x) const {
    assert(x.cols() % in_ == 0);
    return static_cast<int>(x.cols() / in_);
  }

  // x: batch x (in_ch * L)  ->  y: batch x (out_ch * L_out)
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    const Eigen::Index B = x.rows();
    const int L = in_length(x);
    const int Lo = out_length(L);
    assert(Lo >= 1);
    detail::seq_to_channel_major(x, in_, L, xbuf_);
    ensure_shape(col_, static_cast<Eigen::Index>(out_) * k_, B * L);
    col_.noalias() = weight.value.transpose() * xbuf_;
    ensure_shape(y, B, static_cast<Eigen::Index>(out_) * Lo);
    for (Eigen::Index b = 0; b < B; ++b)
      for (Eigen::Index o = 0; o < out_; ++o) y.row(b).segment(o * Lo, Lo).setConstant(bias.value(0, o));
    detail::col2im_add(col_, out_, Lo, k_, s_, p_, L, y);
  }

  // Accumulates dW, db; writes dx (skipped when dx is null). x is the forward's input.
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    const Eigen::Index B = x.rows();
    const int L = in_length(x);
    const int Lo = out_length(L);
    assert(dy.rows() == B && dy.cols() == static_cast<Eigen::Index>(out_) * Lo);
    detail::seq_to_channel_major(x, in_, L, xbuf_);
    detail::im2col(dy, out_, Lo, k_, s_, p_, L, dcol_);  // (out*k) x (B*L)
    weight.grad.noalias() += xbuf_ * dcol_.transpose();
    for (Eigen::Index b = 0; b < B; ++b)
      for (Eigen::Index o = 0; o < out_; ++o) bias.grad(0, o) += dy.row(b).segment(o * Lo, Lo).sum();
    if (dx) {
      ensure_shape(dxbuf_, in_, B * L);
      dxbuf_.noalias() = weight.value * dcol_;
      detail::channel_major_to_seq(dxbuf_, B, L, *dx);
    }
  }

  ParamList<T> params() { return {&weight, &bias}; }

  Param<T> weight, bias;

 private:
  mutable Matrix<T> xbuf_, col_;  // in x (B*L), (out*k) x (B*L)
  Matrix<T> dcol_, dxbuf_;
};

}  // namespace tdgr::nn
