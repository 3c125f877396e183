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
class ConvTranspose1d {
 public:
  ConvTranspose1d() = default;
  ConvTranspose1d(int in_ch, int out_ch, int kernel, const std::string& name, int stride = 1, int padding = 0)
      : in_(in_ch), out_(out_ch), k_(kernel), s_(stride), p_(padding) {
    if (in_ch <= 0 || out_ch <= 0 || kernel <= 0 || stride <= 0 || padding < 0)
      throw std::invalid_argument("ConvTranspose1d " + name + ": invalid geometry");
    weight.name = name + ".weight";
    bias.name = name + ".bias";
    weight.resize(in_ch, out_ch * kernel);
    bias.resize(1, out_ch);
  }

  // PyTorch computes fan_in from weight dim 1 of (in, out, k): fan_in = out_ch * kernel, for both the
  // weight and the bias bound U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
  void init(Rng& rng) {
    init_fan_in(weight, out_ * k_, rng);
    init_fan_in(bias, out_ * k_, rng);
  }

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
  int in_channels() const { return in_; }
  int out_channels() const { return out_; }
  int kernel() const { return k_; }
  int stride() const { return s_; }
  int padding() const { return p_; }

  Param<T> weight, bias;

 private:
  int in_ = 0, out_ = 0, k_ = 1, s_ = 1, p_ = 0;
  mutable Matrix<T> xbuf_, col_;  // in x (B*L), (out*k) x (B*L)
  Matrix<T> dcol_, dxbuf_;
};

}  // namespace tdgr::nn
