#pragma once
// Diffuser's residual linear attention, Residual(PreNorm(C, LinearAttention(C))):
//   n = LayerNorm over the channels at each position (gain g, bias b, eps 1e-5 on the biased variance;
//       Diffuser's helpers.LayerNorm, the same function as nn::ChannelLayerNorm)
//   [q | k | v] = W_qkv n              (1x1 conv without bias, 3 * heads * dim_head outputs; channel
//                                       (part * heads + h) * dim_head + d, as chunk(3) + 'b (h c) d')
//   q *= dim_head^-0.5;  k = softmax of each key channel over the length (keys only, not q)
//   ctx_h = k_h v_h^T                   (dim_head x dim_head, einsum 'bhdn,bhen->bhde')
//   o_h = ctx_h^T q_h                   (dim_head x L, einsum 'bhde,bhdn->bhen')
//   y = x + W_out o + b_out             (1x1 conv with bias, heads * dim_head -> C)
// Parameters carry the reference's state-dict names: <name>.fn.norm.{g,b}, <name>.fn.fn.to_qkv.weight
// (3 heads dim_head x C: PyTorch's (out, in, 1) flattened), <name>.fn.fn.to_out.{weight,bias}.
//
// Two interfaces:
//  - forward / backward on the sequence layout batch x (C * L), like the other nn layers;
//  - forward_clb / backward_clb on the "CLB" layout C x (L * batch), column l * batch + b, which is the
//    sequence layout transposed (see seq_to_clb). The temporal U-net keeps its activations in CLB so
//    that convolutions need no per-sample shuffles; here it lets every per-sample, per-head product run
//    with the batch in the SIMD lanes.
// Buffers are members, reused from call to call.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "trainer/nn/gemm.hpp"
#include "trainer/nn/init.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr::nn {

namespace detail {

// Sequence layout x: batch x (C * L)  ->  CLB layout X: C x (L * batch), X(c, l * B + b) = x(b, c * L + l).
// Viewed as (C * L) x batch, X is x transposed.
template <class T>
void seq_to_clb(const Matrix<T>& x, Eigen::Index C, Matrix<T>& X) {
  const Eigen::Index B = x.rows(), L = x.cols() / C;
  ensure_shape(X, C, L * B);
  Eigen::Map<Matrix<T>>(X.data(), C * L, B) = x.transpose();
}

// The inverse: X: C x (L * batch)  ->  x: batch x (C * L).
template <class T>
void clb_to_seq(const Matrix<T>& X, Eigen::Index B, Matrix<T>& x) {
  const Eigen::Index C = X.rows(), L = X.cols() / B;
  ensure_shape(x, B, C * L);
  x = Eigen::Map<const Matrix<T>>(X.data(), C * L, B).transpose();
}

// Small contractions batched over the samples, which run in the SIMD lanes: buffers are row-major with
// element (row r, position l, sample b) at r * row_stride + l * B + b (the CLB layout).
constexpr Eigen::Index kAttentionLanes = 16;

// R((i * nj + j), b) = scale * sum_l P(i, l, b) Q(j, l, b) for the lanes [b0, b0 + W); R: (ni nj) x B.
template <int W, class T>
void contract_length_lanes(const T* P, Eigen::Index ps, const T* Q, Eigen::Index qs, Eigen::Index ni,
                           Eigen::Index nj, Eigen::Index L, Eigen::Index B, T scale, T* R, Eigen::Index b0) {
  constexpr int JB = 4;
  for (Eigen::Index i = 0; i < ni; ++i)
    for (Eigen::Index j0 = 0; j0 < nj; j0 += JB) {
      const int jb = static_cast<int>(std::min<Eigen::Index>(JB, nj - j0));
      T acc[JB][W] = {};
      for (Eigen::Index l = 0; l < L; ++l) {
        const T* p = P + i * ps + l * B + b0;
        for (int jj = 0; jj < jb; ++jj) {
          const T* q = Q + (j0 + jj) * qs + l * B + b0;
          for (int x = 0; x < W; ++x) acc[jj][x] += p[x] * q[x];
        }
      }
      for (int jj = 0; jj < jb; ++jj) {
        T* r = R + (i * nj + j0 + jj) * B + b0;
        for (int x = 0; x < W; ++x) r[x] = scale * acc[jj][x];
      }
    }
}

template <class T>
void contract_length(const T* P, Eigen::Index ps, const T* Q, Eigen::Index qs, Eigen::Index ni,
                     Eigen::Index nj, Eigen::Index L, Eigen::Index B, T scale, T* R) {
  const Eigen::Index full = B / kAttentionLanes;
  for (Eigen::Index c = 0; c < full; ++c)
    contract_length_lanes<kAttentionLanes>(P, ps, Q, qs, ni, nj, L, B, scale, R, c * kAttentionLanes);
  for (Eigen::Index b = full * kAttentionLanes; b < B; ++b)
    contract_length_lanes<1>(P, ps, Q, qs, ni, nj, L, B, scale, R, b);
}

// S(i, l, b) = scale * sum_j M(i, j, b) Q(j, l, b) for the lanes [b0, b0 + W), where M(i, j, b) is at
// M[(i * mi + j * mj) * B + b] (so either index order of a square matrix per sample).
template <int W, class T>
void contract_index_lanes(const T* M, Eigen::Index mi, Eigen::Index mj, const T* Q, Eigen::Index qs,
                          Eigen::Index ni, Eigen::Index nj, Eigen::Index L, Eigen::Index B, T scale, T* S,
                          Eigen::Index ss, Eigen::Index b0) {
  constexpr int LB = 4;
  for (Eigen::Index i = 0; i < ni; ++i)
    for (Eigen::Index l0 = 0; l0 < L; l0 += LB) {
      const int lb = static_cast<int>(std::min<Eigen::Index>(LB, L - l0));
      T acc[LB][W] = {};
      for (Eigen::Index j = 0; j < nj; ++j) {
        const T* m = M + (i * mi + j * mj) * B + b0;
        for (int ll = 0; ll < lb; ++ll) {
          const T* q = Q + j * qs + (l0 + ll) * B + b0;
          for (int x = 0; x < W; ++x) acc[ll][x] += m[x] * q[x];
        }
      }
      for (int ll = 0; ll < lb; ++ll) {
        T* out = S + i * ss + (l0 + ll) * B + b0;
        for (int x = 0; x < W; ++x) out[x] = scale * acc[ll][x];
      }
    }
}

template <class T>
void contract_index(const T* M, Eigen::Index mi, Eigen::Index mj, const T* Q, Eigen::Index qs,
                    Eigen::Index ni, Eigen::Index nj, Eigen::Index L, Eigen::Index B, T scale, T* S,
                    Eigen::Index ss) {
  const Eigen::Index full = B / kAttentionLanes;
  for (Eigen::Index c = 0; c < full; ++c)
    contract_index_lanes<kAttentionLanes>(M, mi, mj, Q, qs, ni, nj, L, B, scale, S, ss, c * kAttentionLanes);
  for (Eigen::Index b = full * kAttentionLanes; b < B; ++b)
    contract_index_lanes<1>(M, mi, mj, Q, qs, ni, nj, L, B, scale, S, ss, b);
}

}  // namespace detail

template <class T>
class LinearAttention {
 public:
  LinearAttention() = default;
  LinearAttention(int channels, const std::string& name, int heads = 4, int dim_head = 32, double eps = 1e-5)
      : c_(channels), heads_(heads), dh_(dim_head), eps_(eps) {
    if (channels <= 0 || heads <= 0 || dim_head <= 0)
      throw std::invalid_argument("LinearAttention " + name + ": invalid geometry");
    norm_g.name = name + ".fn.norm.g";
    norm_g.resize(1, channels);
    norm_b.name = name + ".fn.norm.b";
    norm_b.resize(1, channels);
    to_qkv.name = name + ".fn.fn.to_qkv.weight";
    to_qkv.resize(3 * hidden(), channels);
    out_weight.name = name + ".fn.fn.to_out.weight";
    out_weight.resize(channels, hidden());
    out_bias.name = name + ".fn.fn.to_out.bias";
    out_bias.resize(1, channels);
    norm_g.value.setOnes();
  }

  // PyTorch's defaults: 1x1 convs U(-1/sqrt(fan_in), 1/sqrt(fan_in)); the norm's gain ones, bias zeros.
  void init(Rng& rng) {
    norm_g.value.setOnes();
    norm_g.grad.setZero();
    norm_b.value.setZero();
    norm_b.grad.setZero();
    init_fan_in(to_qkv, c_, rng);
    init_fan_in(out_weight, hidden(), rng);
    init_fan_in(out_bias, hidden(), rng);
  }

  // ------------------------------------------------------------------ sequence layout
  // x: batch x (C * L)  ->  y: same shape
  void forward(const Matrix<T>& x, Matrix<T>& y) {
    assert(x.cols() % c_ == 0);
    detail::seq_to_clb(x, c_, xs_);
    forward_clb(xs_, x.rows(), ys_);
    detail::clb_to_seq(ys_, x.rows(), y);
  }
  // Accumulates the parameter gradients; writes dx (skipped when dx is null). x is the last forward's
  // input (its intermediates are kept).
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    assert(dy.rows() == x.rows() && dy.cols() == x.cols());
    detail::seq_to_clb(dy, c_, dys_);
    backward_clb(dys_, dx ? &dxs_ : nullptr);
    if (dx) detail::clb_to_seq(dxs_, x.rows(), *dx);
  }

  // ------------------------------------------------------------------ CLB layout
  // X: C x (L * batch)  ->  Y: same shape
  void forward_clb(const Matrix<T>& X, Eigen::Index batch, Matrix<T>& Y) {
    assert(X.rows() == c_ && X.cols() % batch == 0);
    const Eigen::Index B = batch, N = X.cols(), L = N / B, D = dh_, HD = hidden();
    batch_ = B;
    // Layer norm over the channels of every column.
    mean_ = X.colwise().sum() / static_cast<T>(c_);
    xhat_ = X.rowwise() - mean_;
    rstd_ = (xhat_.array().square().colwise().sum() / static_cast<T>(c_) + static_cast<T>(eps_)).rsqrt();
    xhat_.array().rowwise() *= rstd_.array();
    ensure_shape(n_, c_, N);
    n_.array() = (xhat_.array().colwise() * norm_g.value.row(0).transpose().array()).colwise() +
                 norm_b.value.row(0).transpose().array();
    ensure_shape(qkv_, 3 * HD, N);
    product_into(qkv_, to_qkv.value, n_, Accumulate::No);
    // Softmax of each key channel over the length, per sample (the batch runs in the lanes).
    ensure_shape(ks_, HD, N);
    ensure_shape(vec_, 1, B);
    for (Eigen::Index r = 0; r < HD; ++r) {
      auto k = qkv_.row(HD + r);
      auto ks = ks_.row(r);
      auto mx = vec_.row(0).array();
      mx = k.segment(0, B).array();
      for (Eigen::Index l = 1; l < L; ++l) mx = mx.max(k.segment(l * B, B).array());
      for (Eigen::Index l = 0; l < L; ++l)
        ks.segment(l * B, B).array() = (k.segment(l * B, B).array() - mx).exp();
      mx = ks.segment(0, B).array();
      for (Eigen::Index l = 1; l < L; ++l) mx += ks.segment(l * B, B).array();
      mx = mx.inverse();
      for (Eigen::Index l = 0; l < L; ++l) ks.segment(l * B, B).array() *= mx;
    }
    // ctx(h, d, e) = sum_l ks(h d, l) v(h e, l), stored as row (h D + d) D + e of heads D^2 x batch;
    // o(h e, l) = scale sum_d ctx(h, d, e) q(h d, l).
    const T scale = static_cast<T>(1.0 / std::sqrt(static_cast<double>(dh_)));
    ensure_shape(ctx_, heads_ * D * D, B);
    ensure_shape(o_, HD, N);
    for (Eigen::Index h = 0; h < heads_; ++h) {
      T* ctx = ctx_.row(h * D * D).data();
      detail::contract_length(ks_.row(h * D).data(), N, qkv_.row(2 * HD + h * D).data(), N, D, D, L, B, T(1),
                              ctx);
      detail::contract_index(ctx, 1, D, qkv_.row(h * D).data(), N, D, D, L, B, scale, o_.row(h * D).data(),
                             N);
    }
    ensure_shape(Y, c_, N);
    product_into(Y, out_weight.value, o_, Accumulate::No);
    Y.colwise() += out_bias.value.row(0).transpose();
    Y += X;
  }

  // dY: the gradient of the last forward_clb's output. Accumulates the parameter gradients; writes dX
  // when not null.
  void backward_clb(const Matrix<T>& dY, Matrix<T>* dX) {
    const Eigen::Index B = batch_, N = dY.cols(), L = N / B, D = dh_, HD = hidden();
    assert(dY.rows() == c_ && N == n_.cols());
    const T scale = static_cast<T>(1.0 / std::sqrt(static_cast<double>(dh_)));
    product_into(out_weight.grad, dY, o_.transpose(), Accumulate::Yes);
    out_bias.grad.row(0) += dY.rowwise().sum().transpose();
    ensure_shape(do_, HD, N);
    product_into(do_, out_weight.value.transpose(), dY, Accumulate::No);
    ensure_shape(dqkv_, 3 * HD, N);
    ensure_shape(dctx_, D * D, B);
    ensure_shape(dks_, D, N);
    ensure_shape(vec_, 1, B);
    for (Eigen::Index h = 0; h < heads_; ++h) {
      const T* q = qkv_.row(h * D).data();
      const T* v = qkv_.row(2 * HD + h * D).data();
      const T* ks = ks_.row(h * D).data();
      const T* dob = do_.row(h * D).data();
      const T* ctx = ctx_.row(h * D * D).data();
      // o = scale ctx^T q: d ctx(d, e) = scale sum_l q(d, l) do(e, l); d q(d, l) = scale sum_e ctx(d, e)
      // do(e, l)
      detail::contract_length(q, N, dob, N, D, D, L, B, scale, dctx_.data());
      detail::contract_index(ctx, D, 1, dob, N, D, D, L, B, scale, dqkv_.row(h * D).data(), N);
      // ctx = ks v^T: d ks(d, l) = sum_e dctx(d, e) v(e, l); d v(e, l) = sum_d dctx(d, e) ks(d, l)
      detail::contract_index(dctx_.data(), D, 1, v, N, D, D, L, B, T(1), dks_.data(), N);
      detail::contract_index(dctx_.data(), 1, D, ks, N, D, D, L, B, T(1), dqkv_.row(2 * HD + h * D).data(),
                             N);
      // softmax over the length: dk = ks (dks - sum_l dks ks)
      for (Eigen::Index d = 0; d < D; ++d) {
        const auto ksr = ks_.row(h * D + d);
        const auto dks = dks_.row(d);
        auto dot = vec_.row(0).array();
        dot = dks.segment(0, B).array() * ksr.segment(0, B).array();
        for (Eigen::Index l = 1; l < L; ++l)
          dot += dks.segment(l * B, B).array() * ksr.segment(l * B, B).array();
        auto dk = dqkv_.row(HD + h * D + d);
        for (Eigen::Index l = 0; l < L; ++l)
          dk.segment(l * B, B).array() =
              ksr.segment(l * B, B).array() * (dks.segment(l * B, B).array() - dot);
      }
    }
    product_into(to_qkv.grad, dqkv_, n_.transpose(), Accumulate::Yes);
    ensure_shape(dn_, c_, N);
    product_into(dn_, to_qkv.value.transpose(), dqkv_, Accumulate::No);
    norm_g.grad.row(0) += (dn_.array() * xhat_.array()).rowwise().sum().matrix().transpose();
    norm_b.grad.row(0) += dn_.rowwise().sum().transpose();
    if (!dX) return;
    // Layer-norm backward per column: dx = rstd (dxhat - mean_c dxhat - xhat mean_c(dxhat xhat)).
    dn_.array().colwise() *= norm_g.value.row(0).transpose().array();  // dxhat
    m1_ = dn_.colwise().sum() / static_cast<T>(c_);
    m2_ = (dn_.array() * xhat_.array()).colwise().sum().matrix() / static_cast<T>(c_);
    ensure_shape(*dX, c_, N);
    dX->array() =
        ((dn_.rowwise() - m1_).array() - xhat_.array().rowwise() * m2_.array()).rowwise() * rstd_.array();
    *dX += dY;
  }

  // In the reference's order (PreNorm registers fn before norm).
  ParamList<T> params() { return {&to_qkv, &out_weight, &out_bias, &norm_g, &norm_b}; }
  int channels() const { return c_; }
  int heads() const { return heads_; }
  int dim_head() const { return dh_; }
  int hidden() const { return heads_ * dh_; }

  Param<T> norm_g, norm_b, to_qkv, out_weight, out_bias;

 private:
  int c_ = 1, heads_ = 4, dh_ = 32;
  double eps_ = 1e-5;
  Eigen::Index batch_ = 0;
  // Forward intermediates kept for backward: the normalised input (xhat), 1/std per column, the norm's
  // output, the projections, the key softmax, the per-(sample, head) contexts, the attention output.
  RowVector<T> mean_, rstd_, m1_, m2_;
  Matrix<T> xhat_, n_, qkv_, ks_, ctx_, o_;
  Matrix<T> do_, dqkv_, dctx_, dks_, dn_, vec_;
  Matrix<T> xs_, ys_, dys_, dxs_;  // sequence-layout conversions
};

}  // namespace tdgr::nn
