#pragma once
// The temporal U-net denoiser of t-DGR and DGR: Janner's Diffuser TemporalUnet as the t-DGR reference
// uses it (methods/t-dgr/unet.py; methods/dgr/unet.py for DGR). Windows of H frames are sequences of
// length H; the noisy state channels (39) get the clean task one-hot (10) appended as constant channels,
// so the net sees 49 channels and outputs 49, of which the first 39 are epsilon.
//
//   time MLPs   sinusoid(dim) -> Linear(dim, 4 dim) -> Mish -> Linear(4 dim, dim), one for the diffusion
//               step and (traj_time) one for the trajectory step, separate weights
//   res block   ConvBlock(in, out) + Linear(Mish(t_emb)) -> ConvBlock(out, out) [+ Linear(Mish(j_emb))]
//               + (1x1 conv | identity)(x); ConvBlock = Conv1d(k5, same) -> GroupNorm(8) -> Mish
//   down        per level: res, res, attention, Conv1d(k3, s2, p1) except on the last level
//   middle      res, attention, res
//   up          per level (all but the first down level, deepest first): concat skip, res, res, attention,
//               ConvTranspose1d(k4, s2, p1) -- on every up level, as in the reference, so the full-length
//               skip is never used
//   final       ConvBlock(dim, dim, k5) -> Conv1d(dim, 49, 1); with input_skip the 1x1 conv reads
//               [ConvBlock output; the net's input] (dim + 49 channels)
// Attention (if enabled) is nn::LinearAttention (residual, pre channel-LayerNorm, 4 heads x 32).
// Internally activations are channels x (length * batch) (see unet_detail below).
// Parameters carry the reference's state-dict names and order. Weights start as PyTorch's defaults.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/diffusion/denoiser.hpp"
#include "trainer/nn/affine.hpp"
#include "trainer/nn/conv_geometry.hpp"
#include "trainer/nn/init.hpp"
#include "trainer/nn/team_product.hpp"
#include "trainer/nn/tensor.hpp"
#include "trainer/thread_team.hpp"

namespace tdgr::diffusion {

struct TemporalUnetConfig {
  int horizon = 16;         // frames per window (sequence length); divisible by 2^(levels - 1)
  int state_channels = 39;  // noised channels, predicted as epsilon
  int cond_channels = 10;   // clean conditioning channels (task one-hot), broadcast over the window
  int dim = 32;             // width of the first level and size of the time embeddings
  std::vector<int> dim_mults{1, 2, 4, 8};
  bool attention = true;
  bool traj_time = true;  // t-DGR's trajectory-time path; false = DGR's single time path
  // The noisy input (49 channels) concatenated to the final 1x1 conv's input, so the output sees x_t
  // directly. Not in the reference (whose 128-wide last level carries 2048 numbers a frame pair); a
  // 32-wide net carries 512 numbers through its last level, fewer than a 39 x 16 window, and cannot
  // pass the noise that epsilon prediction must return without it.
  bool input_skip = false;

  // The reference's generator: dim 128, mults 1,2,4,8, attention; 66,216,241 parameters with the
  // trajectory-time path (t-DGR), 65,093,809 without (DGR, paper().with_traj_time(false)).
  static TemporalUnetConfig paper();
  // The paper's layout (4 levels, attention, both time paths) at a quarter of its width (layout
  // "quarter", called "default" before it was clear no preset uses it): dim 32, mults 1,2,4,8,
  // attention, H 16; 4,530,289 parameters (t-DGR), about 30 training steps/s at batch 32 on one thread
  // (bench/bench_unet.cpp). The member defaults above are this configuration.
  static TemporalUnetConfig quarter_paper();
  // Smaller and about 3x faster to train and sample (layout "small", the quick and default presets'):
  // dim 32, mults 1,2,4, no attention; 1,045,169 parameters (t-DGR), the PyTorch peer's CPU configuration.
  static TemporalUnetConfig small();
  TemporalUnetConfig with_traj_time(bool on) const {
    TemporalUnetConfig c = *this;
    c.traj_time = on;
    return c;
  }

  int in_channels() const { return state_channels + cond_channels; }
  // Throws std::invalid_argument when the geometry cannot be built.
  void validate() const;
  // The parameter count, computed from the layout alone (no network is built).
  long long parameter_count() const;
};

template <class T>
class TemporalUnet final : public Denoiser<T> {
 public:
  // Builds the net and initialises it from Rng(seed) (PyTorch's default initialisation).
  TemporalUnet(const TemporalUnetConfig& cfg, std::uint64_t seed);
  ~TemporalUnet() override;
  TemporalUnet(const TemporalUnet&) = delete;
  TemporalUnet& operator=(const TemporalUnet&) = delete;

  int data_dim() const override { return cfg_.state_channels * cfg_.horizon; }
  int cond_dim() const override { return cfg_.cond_channels; }
  bool uses_traj_time() const override { return cfg_.traj_time; }

  // in.x: B x (state_channels * H), channel-major; in.t: B diffusion steps; in.traj_t: B trajectory
  // steps (required when traj_time, ignored otherwise); in.cond: B x cond_channels (required when
  // cond_channels > 0). eps: B x (state_channels * H).
  void forward(const DenoiserInput<T>& in, nn::Matrix<T>& eps) override;
  void backward(const nn::Matrix<T>& d_eps) override;
  nn::ParamList<T> params() override;
  std::unique_ptr<Denoiser<T>> clone() const override;

  // Re-initialises every parameter from rng, in the reference's construction order; zeroes the gradients.
  void init(Rng& rng);
  const TemporalUnetConfig& config() const { return cfg_; }
  long long num_params() const;

 private:
  struct Net;
  TemporalUnetConfig cfg_;
  std::unique_ptr<Net> net_;
};

extern template class TemporalUnet<float>;
extern template class TemporalUnet<double>;

// ------------------------------------------------------------------------------------------------
// The U-net's layers. Inside the net every activation is in the CLB layout, channels x (length * batch)
// with column l * batch + b (nn::detail::seq_to_clb: the sequence layout transposed), so that
//  - a convolution's im2col is one contiguous copy per (channel, tap) and its product lands directly in
//    the next layer's layout (no per-sample scatter), the bias and time embeddings are row broadcasts;
//  - normalisations and attention run with the batch in the SIMD lanes.
// They compute exactly nn::Conv1d, nn::ConvTranspose1d, nn::GroupNorm and nn::Mish (same parameter
// layout, names and initialisation); the tests compare them through the layout conversion. Kept in the
// header for those tests. Their products and element-wise passes run on the calling thread's active team
// (thread_team.hpp's TeamScope, set by whoever trains the net), split so that the results are the same
// for every thread count; with no team they run on the caller alone.
namespace unet_detail {

// The output positions l in [0, n) whose source position l * s - p + j lies inside [0, L).
inline void valid_range(Eigen::Index L, int j, int s, int p, Eigen::Index n, Eigen::Index& lo,
                        Eigen::Index& hi) {
  const Eigen::Index a = p - j, b = L - 1 + p - j;  // l s >= a and l s <= b
  const Eigen::Index first = a <= 0 ? 0 : (a + s - 1) / s;
  const Eigen::Index last = b < 0 ? -1 : b / s;
  lo = std::min<Eigen::Index>(first, n);
  hi = std::max<Eigen::Index>(lo, std::min<Eigen::Index>(last + 1, n));
}

// nn::Conv1d on CLB activations: X in x (L * B)  ->  Y out x (Lo * B). Weight (out x in * k) as PyTorch's
// (out, in, k) flattened; fan-in initialisation. Stride 1 (the k5 convs): one product per tap; strided
// (the downsampling): im2col, one contiguous copy per (channel, tap) run; k1: a single product.
template <class T>
class Conv1d : public nn::ConvGeometry {
 public:
  Conv1d() = default;
  Conv1d(int in_ch, int out_ch, int kernel, const std::string& name, int stride = 1, int padding = 0)
      : ConvGeometry(nn::ConvKind::Forward, in_ch, out_ch, kernel, name, stride, padding) {
    shape_params(weight, bias, name);
  }
  void init(Rng& rng) { init_params(weight, bias, rng); }
  Eigen::Index out_length(Eigen::Index L) const { return (L + 2 * p_ - k_) / s_ + 1; }

  void forward(const nn::Matrix<T>& X, Eigen::Index batch, nn::Matrix<T>& Y) {
    const Eigen::Index B = batch, L = X.cols() / B, Lo = out_length(L);
    ThreadTeam* team = active_team();
    batch_ = B;
    nn::ensure_shape(Y, out_, Lo * B);
    if (per_tap()) {
      // Y = b + sum_j W_j X shifted by j - p: one product per tap over the positions it reaches, so no
      // im2col and no work on the zero padding (which matters at short lengths).
      repack(team);
      for (Eigen::Index o = 0; o < out_; ++o) Y.row(o).setConstant(bias.value(0, o));
      for (int j = 0; j < k_; ++j) {
        Eigen::Index lo, hi;
        valid_range(L, j, 1, p_, Lo, lo, hi);
        if (hi > lo)
          nn::team_product(team, Y.middleCols(lo * B, (hi - lo) * B), wt_.middleRows(j * out_, out_),
                           X.middleCols((lo - p_ + j) * B, (hi - lo) * B), nn::Accumulate::Yes);
      }
      return;
    }
    const nn::Matrix<T>* src = &X;
    if (!pointwise()) {
      nn::ensure_shape(col_, static_cast<Eigen::Index>(in_) * k_, Lo * B);
      for (int j = 0; j < k_; ++j) {
        Eigen::Index lo, hi;
        valid_range(L, j, s_, p_, Lo, lo, hi);
        for (Eigen::Index c = 0; c < in_; ++c) {
          auto dst = col_.row(c * k_ + j);
          const auto x = X.row(c);
          dst.head(lo * B).setZero();
          dst.segment(hi * B, (Lo - hi) * B).setZero();
          if (s_ == 1) {
            dst.segment(lo * B, (hi - lo) * B) = x.segment((lo - p_ + j) * B, (hi - lo) * B);
          } else {
            for (Eigen::Index l = lo; l < hi; ++l)
              dst.segment(l * B, B) = x.segment((l * s_ - p_ + j) * B, B);
          }
        }
      }
      src = &col_;
    }
    nn::team_product(team, Y, weight.value, *src, nn::Accumulate::No);
    Y.colwise() += bias.value.row(0).transpose();
  }

  // X: the last forward's input. Accumulates dW, db; writes dX when not null.
  void backward(const nn::Matrix<T>& X, const nn::Matrix<T>& dY, nn::Matrix<T>* dX) {
    const Eigen::Index B = batch_, L = X.cols() / B, Lo = dY.cols() / B;
    ThreadTeam* team = active_team();
    bias.grad.row(0) += dY.rowwise().sum().transpose();
    if (per_tap()) {
      nn::ensure_shape(dwt_, static_cast<Eigen::Index>(k_) * out_, in_);
      if (dX) {
        nn::ensure_shape(*dX, in_, L * B);
        dX->setZero();
      }
      for (int j = 0; j < k_; ++j) {
        Eigen::Index lo, hi;
        valid_range(L, j, 1, p_, Lo, lo, hi);
        auto dw = dwt_.middleRows(j * out_, out_);
        if (hi <= lo) {
          dw.setZero();
          continue;
        }
        const auto dy = dY.middleCols(lo * B, (hi - lo) * B);
        nn::team_product(team, dw, dy, X.middleCols((lo - p_ + j) * B, (hi - lo) * B).transpose(),
                         nn::Accumulate::No);
        if (dX)
          nn::team_product(team, dX->middleCols((lo - p_ + j) * B, (hi - lo) * B),
                           wt_.middleRows(j * out_, out_).transpose(), dy, nn::Accumulate::Yes);
      }
      // Back to PyTorch's layout; rows are independent, so they are shared out when large.
      nn::team_ranges(team, out_, rows_per_part(), [&](Eigen::Index o0, Eigen::Index o1) {
        for (Eigen::Index o = o0; o < o1; ++o) {
          T* g = weight.grad.row(o).data();
          for (int j = 0; j < k_; ++j) {
            const T* d = dwt_.row(j * out_ + o).data();
            for (Eigen::Index c = 0; c < in_; ++c) g[c * k_ + j] += d[c];
          }
        }
      });
      return;
    }
    nn::team_product(team, weight.grad, dY, (pointwise() ? X : col_).transpose(), nn::Accumulate::Yes);
    if (!dX) return;
    nn::ensure_shape(*dX, in_, L * B);
    if (pointwise()) {
      nn::team_product(team, *dX, weight.value.transpose(), dY, nn::Accumulate::No);
      return;
    }
    nn::ensure_shape(dcol_, static_cast<Eigen::Index>(in_) * k_, Lo * B);
    nn::team_product(team, dcol_, weight.value.transpose(), dY, nn::Accumulate::No);
    dX->setZero();
    for (int j = 0; j < k_; ++j) {
      Eigen::Index lo, hi;
      valid_range(L, j, s_, p_, Lo, lo, hi);
      for (Eigen::Index c = 0; c < in_; ++c) {
        const auto src = dcol_.row(c * k_ + j);
        auto dx = dX->row(c);
        if (s_ == 1) {
          dx.segment((lo - p_ + j) * B, (hi - lo) * B) += src.segment(lo * B, (hi - lo) * B);
        } else {
          for (Eigen::Index l = lo; l < hi; ++l)
            dx.segment((l * s_ - p_ + j) * B, B) += src.segment(l * B, B);
        }
      }
    }
  }

  nn::ParamList<T> params() { return {&weight, &bias}; }
  nn::Param<T> weight, bias;

 private:
  bool pointwise() const { return k_ == 1 && s_ == 1 && p_ == 0; }
  bool per_tap() const { return k_ > 1 && s_ == 1; }
  // wt_ = the weight tap-major, (k * out) x in: rows j * out .. (j + 1) * out are W_j (out x in). A
  // third of the paper U-net's forward on one thread (it moves every weight), so shared out by rows.
  void repack(ThreadTeam* team) {
    nn::ensure_shape(wt_, static_cast<Eigen::Index>(k_) * out_, in_);
    nn::team_ranges(team, out_, rows_per_part(), [&](Eigen::Index o0, Eigen::Index o1) {
      for (Eigen::Index o = o0; o < o1; ++o) {
        const T* w = weight.value.row(o).data();
        for (int j = 0; j < k_; ++j) {
          T* dst = wt_.row(j * out_ + o).data();
          for (Eigen::Index c = 0; c < in_; ++c) dst[c] = w[c * k_ + j];
        }
      }
    });
  }
  // Rows of the weight per share of a re-layout: about min_split_elements() weights.
  Eigen::Index rows_per_part() const {
    return std::max<Eigen::Index>(1, nn::min_split_elements() / (static_cast<Eigen::Index>(in_) * k_));
  }
  Eigen::Index batch_ = 1;
  nn::Matrix<T> col_, dcol_;  // strided: (in * k) x (Lo * B)
  nn::Matrix<T> wt_, dwt_;    // stride 1: the weight and its gradient, tap-major
};

// nn::ConvTranspose1d on CLB activations: X in x (L * B)  ->  Y out x (Lo * B), Lo = (L - 1) s - 2p + k.
// Weight (in x out * k) as PyTorch's (in, out, k) flattened; fan-in from out * k as PyTorch.
template <class T>
class ConvTranspose1d : public nn::ConvGeometry {
 public:
  ConvTranspose1d() = default;
  ConvTranspose1d(int in_ch, int out_ch, int kernel, const std::string& name, int stride = 1, int padding = 0)
      : ConvGeometry(nn::ConvKind::Transposed, in_ch, out_ch, kernel, name, stride, padding) {
    shape_params(weight, bias, name);
  }
  void init(Rng& rng) { init_params(weight, bias, rng); }
  Eigen::Index out_length(Eigen::Index L) const { return (L - 1) * s_ - 2 * p_ + k_; }

  void forward(const nn::Matrix<T>& X, Eigen::Index batch, nn::Matrix<T>& Y) {
    const Eigen::Index B = batch, L = X.cols() / B, Lo = out_length(L);
    batch_ = B;
    nn::ensure_shape(z_, static_cast<Eigen::Index>(out_) * k_, L * B);
    // z(o k + j, l) feeds output position l s - p + j
    nn::team_product(active_team(), z_, weight.value.transpose(), X, nn::Accumulate::No);
    nn::ensure_shape(Y, out_, Lo * B);
    for (Eigen::Index o = 0; o < out_; ++o) Y.row(o).setConstant(bias.value(0, o));
    for (int j = 0; j < k_; ++j) {
      Eigen::Index lo, hi;
      valid_range(Lo, j, s_, p_, L, lo, hi);
      for (Eigen::Index o = 0; o < out_; ++o) {
        const auto z = z_.row(o * k_ + j);
        auto y = Y.row(o);
        for (Eigen::Index l = lo; l < hi; ++l) y.segment((l * s_ - p_ + j) * B, B) += z.segment(l * B, B);
      }
    }
  }

  void backward(const nn::Matrix<T>& X, const nn::Matrix<T>& dY, nn::Matrix<T>* dX) {
    const Eigen::Index B = batch_, L = X.cols() / B;
    nn::ensure_shape(dz_, static_cast<Eigen::Index>(out_) * k_, L * B);
    const Eigen::Index Lo = dY.cols() / B;
    for (int j = 0; j < k_; ++j) {
      Eigen::Index lo, hi;
      valid_range(Lo, j, s_, p_, L, lo, hi);
      for (Eigen::Index o = 0; o < out_; ++o) {
        auto dz = dz_.row(o * k_ + j);
        const auto dy = dY.row(o);
        dz.head(lo * B).setZero();
        dz.segment(hi * B, (L - hi) * B).setZero();
        for (Eigen::Index l = lo; l < hi; ++l) dz.segment(l * B, B) = dy.segment((l * s_ - p_ + j) * B, B);
      }
    }
    ThreadTeam* team = active_team();
    nn::team_product(team, weight.grad, X, dz_.transpose(), nn::Accumulate::Yes);
    bias.grad.row(0) += dY.rowwise().sum().transpose();
    if (!dX) return;
    nn::ensure_shape(*dX, in_, L * B);
    nn::team_product(team, *dX, weight.value, dz_, nn::Accumulate::No);
  }

  nn::ParamList<T> params() { return {&weight, &bias}; }
  nn::Param<T> weight, bias;

 private:
  Eigen::Index batch_ = 1;
  nn::Matrix<T> z_, dz_;  // (out * k) x (L * B)
};

// nn::GroupNorm(groups, channels, eps 1e-5, affine) on CLB activations: per sample and group, mean and
// biased variance over the group's channels and all positions.
template <class T>
class GroupNorm {
 public:
  GroupNorm() = default;
  GroupNorm(int groups, int channels, const std::string& name, double eps = 1e-5)
      : groups_(groups), channels_(channels), eps_(eps) {
    if (groups <= 0 || channels <= 0 || channels % groups != 0)
      throw std::invalid_argument("GroupNorm " + name + ": channels must be a multiple of groups");
    nn::make_affine(weight, bias, channels, name);
  }
  void init(Rng& /*rng*/) { nn::reset_affine(weight, bias); }

  void forward(const nn::Matrix<T>& X, Eigen::Index batch, nn::Matrix<T>& Y) {
    const Eigen::Index B = batch, L = X.cols() / B, cpg = channels_ / groups_;
    const T inv_n = T(1) / static_cast<T>(cpg * L);
    batch_ = B;
    nn::ensure_shape(mean_, groups_, B);
    nn::ensure_shape(rstd_, groups_, B);
    nn::ensure_shape(Y, channels_, X.cols());
    team_run(X.size() >= nn::min_split_elements() ? active_team() : nullptr, groups_, [&](Eigen::Index g) {
      auto m = mean_.row(g).array();
      auto v = rstd_.row(g).array();
      m.setZero();
      v.setZero();
      for (Eigen::Index r = g * cpg; r < (g + 1) * cpg; ++r)
        for (Eigen::Index l = 0; l < L; ++l) m += X.row(r).segment(l * B, B).array();
      m *= inv_n;
      for (Eigen::Index r = g * cpg; r < (g + 1) * cpg; ++r)
        for (Eigen::Index l = 0; l < L; ++l) v += (X.row(r).segment(l * B, B).array() - m).square();
      v = (v * inv_n + static_cast<T>(eps_)).rsqrt();
      for (Eigen::Index r = g * cpg; r < (g + 1) * cpg; ++r) {
        const T ga = weight.value(0, r), be = bias.value(0, r);
        for (Eigen::Index l = 0; l < L; ++l)
          Y.row(r).segment(l * B, B).array() = (X.row(r).segment(l * B, B).array() - m) * v * ga + be;
      }
    });
  }

  void backward(const nn::Matrix<T>& X, const nn::Matrix<T>& dY, nn::Matrix<T>* dX) {
    const Eigen::Index B = batch_, L = X.cols() / B, cpg = channels_ / groups_;
    const T inv_n = T(1) / static_cast<T>(cpg * L);
    nn::ensure_shape(s1_, groups_, B);
    nn::ensure_shape(s2_, groups_, B);
    if (dX) nn::ensure_shape(*dX, channels_, X.cols());
    team_run(X.size() >= nn::min_split_elements() ? active_team() : nullptr, groups_, [&](Eigen::Index g) {
      const auto m = mean_.row(g).array();
      const auto v = rstd_.row(g).array();
      auto s1 = s1_.row(g).array();  // sum over the group of dxhat, per sample
      auto s2 = s2_.row(g).array();  // sum of dxhat * xhat
      s1.setZero();
      s2.setZero();
      for (Eigen::Index r = g * cpg; r < (g + 1) * cpg; ++r) {
        const T ga = weight.value(0, r);
        T sg = 0, sb = 0;
        for (Eigen::Index l = 0; l < L; ++l) {
          const auto dy = dY.row(r).segment(l * B, B).array();
          const auto xhat = (X.row(r).segment(l * B, B).array() - m) * v;
          sg += (dy * xhat).sum();
          sb += dy.sum();
          s1 += dy * ga;
          s2 += dy * ga * xhat;
        }
        weight.grad(0, r) += sg;
        bias.grad(0, r) += sb;
      }
      if (!dX) return;
      s1 *= inv_n;
      s2 *= inv_n;
      for (Eigen::Index r = g * cpg; r < (g + 1) * cpg; ++r) {
        const T ga = weight.value(0, r);
        for (Eigen::Index l = 0; l < L; ++l) {
          const auto xhat = (X.row(r).segment(l * B, B).array() - m) * v;
          dX->row(r).segment(l * B, B).array() =
              v * (dY.row(r).segment(l * B, B).array() * ga - s1 - xhat * s2);
        }
      }
    });
  }

  nn::ParamList<T> params() { return {&weight, &bias}; }
  nn::Param<T> weight, bias;

 private:
  int groups_ = 1, channels_ = 1;
  double eps_ = 1e-5;
  Eigen::Index batch_ = 1;
  nn::Matrix<T> mean_, rstd_, s1_, s2_;  // groups x B
};

// Mish as x * tanh(softplus(x)) = x * n / (n + 2), n = e^x (e^x + 2): one exp, vectorised by Eigen.
// Same values as nn::Mish (to rounding).
constexpr Eigen::Index kMishChunk = 256;
constexpr Eigen::Index kMishRun =
    128 * kMishChunk;  // elements a worker takes at least (element-wise: any split)
template <class T>
using MishChunk = Eigen::Array<T, Eigen::Dynamic, 1, 0, kMishChunk, 1>;  // on the stack, no allocation

template <class T>
void mish_forward(const nn::Matrix<T>& x, nn::Matrix<T>& y) {
  nn::ensure_shape(y, x.rows(), x.cols());
  nn::team_ranges(active_team(), x.size(), kMishRun, [&](Eigen::Index begin, Eigen::Index end) {
    MishChunk<T> n;
    for (Eigen::Index i = begin; i < end; i += kMishChunk) {
      const Eigen::Index m = std::min(kMishChunk, end - i);
      const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> xs(x.data() + i, m);
      Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>> ys(y.data() + i, m);
      n = xs.min(T(20)).exp();
      n = n * (n + T(2));
      ys = xs * n / (n + T(2));
    }
  });
}

// dy/dx = n / (n + 2) + x * 4 e (e + 1) / (n + 2)^2, e = e^x
template <class T>
void mish_backward(const nn::Matrix<T>& x, const nn::Matrix<T>& dy, nn::Matrix<T>& dx) {
  nn::ensure_shape(dx, x.rows(), x.cols());
  nn::team_ranges(active_team(), x.size(), kMishRun, [&](Eigen::Index begin, Eigen::Index end) {
    MishChunk<T> e, inv;
    for (Eigen::Index i = begin; i < end; i += kMishChunk) {
      const Eigen::Index m = std::min(kMishChunk, end - i);
      const Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>> xs(x.data() + i, m), dys(dy.data() + i, m);
      Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>> dxs(dx.data() + i, m);
      e = xs.min(T(20)).exp();
      inv = (e * (e + T(2)) + T(2)).inverse();
      dxs = dys * (e * (e + T(2)) * inv + xs * (T(4) * e * (e + T(1))) * inv.square());
    }
  });
}

}  // namespace unet_detail

}  // namespace tdgr::diffusion
