// Test oracle (tests/oracle/README.md).
#pragma once
// PyTorch's nn.GroupNorm(groups, channels, eps=1e-5, affine=True) on the sequence layout
// batch x (channels * L): for each sample and group, the (channels / groups) * L values are normalised
// with their mean and biased variance, then scaled and shifted per channel:
//   y = (x - mean) / sqrt(var + eps) * weight[c] + bias[c]
// weight starts at ones and bias at zeros. Because the layout is channel-major, one group of one sample
// is a contiguous run of (channels / groups) * L values in its row. L is read from the input's width.
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/nn/affine.hpp"

namespace tdgr::nn {

template <class T>
class GroupNorm {
 public:
  GroupNorm() = default;
  GroupNorm(int groups, int channels, const std::string& name, double eps = 1e-5)
      : groups_(groups), channels_(channels), eps_(eps) {
    if (groups <= 0 || channels <= 0 || channels % groups != 0)
      throw std::invalid_argument("GroupNorm " + name + ": channels must be a multiple of groups");
    make_affine(weight, bias, channels, name);
  }

  void reset_parameters() { reset_affine(weight, bias); }
  void init(Rng& /*rng*/) { reset_parameters(); }  // deterministic, as PyTorch

  // x: batch x (channels * L)  ->  y: same shape
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    assert(x.cols() % channels_ == 0);
    const Eigen::Index B = x.rows(), L = x.cols() / channels_, cpg = channels_ / groups_, n = cpg * L;
    ensure_shape(y, B, x.cols());
    for (Eigen::Index b = 0; b < B; ++b)
      for (Eigen::Index g = 0; g < groups_; ++g) {
        const auto xs = x.row(b).segment(g * n, n).array();
        auto ys = y.row(b).segment(g * n, n).array();
        const T mean = xs.mean();
        const T rstd = T(1) / std::sqrt((xs - mean).square().mean() + static_cast<T>(eps_));
        for (Eigen::Index c = 0; c < cpg; ++c) {
          const Eigen::Index ch = g * cpg + c;
          const T a = weight.value(0, ch) * rstd;
          const T shift = bias.value(0, ch) - mean * a;
          ys.segment(c * L, L) = xs.segment(c * L, L) * a + shift;
        }
      }
  }

  // Accumulates dweight, dbias; writes dx (skipped when dx is null). x is the forward's input.
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    assert(x.cols() % channels_ == 0 && dy.rows() == x.rows() && dy.cols() == x.cols());
    const Eigen::Index B = x.rows(), L = x.cols() / channels_, cpg = channels_ / groups_, n = cpg * L;
    if (dx) ensure_shape(*dx, B, x.cols());
    for (Eigen::Index b = 0; b < B; ++b)
      for (Eigen::Index g = 0; g < groups_; ++g) {
        const auto xs = x.row(b).segment(g * n, n).array();
        const auto dys = dy.row(b).segment(g * n, n).array();
        const T mean = xs.mean();
        const T rstd = T(1) / std::sqrt((xs - mean).square().mean() + static_cast<T>(eps_));
        // sum1 = sum(dxhat), sum2 = sum(dxhat * xhat) with dxhat = dy * weight[c], xhat = (x - mean) rstd
        T sum1 = 0, sum2 = 0;
        for (Eigen::Index c = 0; c < cpg; ++c) {
          const Eigen::Index ch = g * cpg + c;
          const T sdy = dys.segment(c * L, L).sum();
          const T sdyx = (dys.segment(c * L, L) * (xs.segment(c * L, L) - mean)).sum() * rstd;
          weight.grad(0, ch) += sdyx;
          bias.grad(0, ch) += sdy;
          sum1 += weight.value(0, ch) * sdy;
          sum2 += weight.value(0, ch) * sdyx;
        }
        if (!dx) continue;
        auto dxs = dx->row(b).segment(g * n, n).array();
        const T m1 = sum1 / static_cast<T>(n), m2 = sum2 / static_cast<T>(n);
        // dx = rstd * (dxhat - mean(dxhat) - xhat * mean(dxhat * xhat))
        for (Eigen::Index c = 0; c < cpg; ++c) {
          const T wc = weight.value(0, g * cpg + c);
          dxs.segment(c * L, L) =
              rstd * (dys.segment(c * L, L) * wc - m1 - (xs.segment(c * L, L) - mean) * (rstd * m2));
        }
      }
  }

  ParamList<T> params() { return {&weight, &bias}; }
  int groups() const { return groups_; }
  int channels() const { return channels_; }
  double eps() const { return eps_; }

  Param<T> weight, bias;

 private:
  int groups_ = 1, channels_ = 1;
  double eps_ = 1e-5;
};

}  // namespace tdgr::nn
