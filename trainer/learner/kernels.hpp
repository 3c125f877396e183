#pragma once
// The learner's SIMD kernels: the products of its forward and backward passes with bias, ReLU and Adam in
// their epilogues. Private to trainer/learner.cpp.
#ifndef TDGR_LEARNER_INTERNAL
#error "private to trainer/learner.cpp"
#endif
#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <type_traits>

#include "trainer/nn/adam.hpp"

namespace tdgr::learner_detail {

// ---------------------------------------------------------------------------------------------------
// Kernels. Every product is written as broadcast-times-packet tiles:
//   acc[r][v] = sum over k, in order, of a(r, k) * b(k, packet v)     (one fused multiply-add per k)
// a(r, k) is a scalar read with any strides, b(k, .) a run of packets. Each output element is one
// accumulator lane whose k-order does not depend on the tile it falls in, so any split of the outputs
// (between tiles or threads) gives bit-identical results.
//   forward  zT[o][b]  = sum_i W[o][i] hT[i][b]   a = W (row o),    b = activations, feature-major
//   dx       dz'[b][i] = sum_o dz[b][o] W[o][i]   a = dz (row b),   b = rows of W
//   dW       g[o][i]   = sum_b dz[b][o] h[b][i]   a = dz (column o), b = activations, batch-major
// dx's sum over o is the one sum taken in pieces: always two fixed parts of the rows of W, each summed in
// order, then added part 0 + part 1, whatever the number of threads (see the engine).
// ---------------------------------------------------------------------------------------------------

using Packet = Eigen::internal::packet_traits<float>::type;
constexpr int kW = static_cast<int>(sizeof(Packet) / sizeof(float));  // floats per packet
constexpr int kNV = 2;                                                // packets per tile row
constexpr int kBlock = kNV * kW;                                      // columns of a dx / dW block
#if defined(EIGEN_VECTORIZE_AVX512) || defined(__aarch64__)           // 32 vector registers
constexpr int kFwdRows = 12;
constexpr int kBwdRows = 8;
#else
constexpr int kFwdRows = 6;
constexpr int kBwdRows = 6;
#endif
constexpr int kGroupRows = 64;      // rows of weight gradient computed before their Adam update
constexpr int kRowUnit = 8;         // a layer's rows are shared out in units of this many
constexpr int kParts = 2;           // dx sums over the rows of W in two fixed parts, then adds them
constexpr int kPredictChunk = 256;  // predict() runs larger batches in chunks of this many rows
// Buffers are sized for this batch at construction: predict's chunk, so that labelling the first replay
// does not grow them in the middle of a run (its memory is set from the start; larger training batches
// still grow them at their first step).
constexpr int kInitialBatch = kPredictChunk;

using Index = std::ptrdiff_t;
inline Index round_up(Index n, Index m) { return (n + m - 1) / m * m; }
inline int ceil_div(int n, int m) { return (n + m - 1) / m; }

// Calls f(std::integral_constant<int, n>) for 1 <= n <= N.
template <int N, class F>
inline void with_rows(int n, F&& f) {
  if constexpr (N > 0) {
    if (n == N)
      f(std::integral_constant<int, N>{});
    else
      with_rows<N - 1>(n, f);
  }
}

// Partial: the last packet of every b row holds only `last` valid floats (read through a zeroed copy).
// The tile functions below are kept out of line and tile() inlined into them, so that the accumulators
// are allocated to registers the same way wherever the tiles are called from.
template <int R, int NV, bool Partial = false>
EIGEN_ALWAYS_INLINE void tile(const float* a, Index ar, Index ak, const float* b, Index ldb, int K,
                              Packet (&acc)[R][NV], int last = kW) {
  using namespace Eigen::internal;
  for (int r = 0; r < R; ++r)
    for (int v = 0; v < NV; ++v) acc[r][v] = pset1<Packet>(0.0f);
  alignas(64) float tail[kW] = {};
  for (int k = 0; k < K; ++k) {
    const float* bk = b + k * ldb;
    Packet bv[NV];
    for (int v = 0; v < NV; ++v) {
      if (Partial && v == NV - 1) {
        std::memcpy(tail, bk + v * kW, sizeof(float) * static_cast<size_t>(last));
        bv[v] = pload<Packet>(tail);
      } else {
        bv[v] = ploadu<Packet>(bk + v * kW);
      }
    }
    const float* ap = a + k * ak;
    for (int r = 0; r < R; ++r) {
      const Packet s = pset1<Packet>(ap[r * ar]);
      for (int v = 0; v < NV; ++v) acc[r][v] = pmadd(s, bv[v], acc[r][v]);
    }
  }
}

// Stores the first n floats of a packet (n <= kW).
inline void store_n(float* to, const Packet& x, int n) {
  if (n == kW) {
    Eigen::internal::pstoreu(to, x);
  } else {
    alignas(64) float t[kW];
    Eigen::internal::pstore(t, x);
    std::memcpy(to, t, sizeof(float) * static_cast<size_t>(n));
  }
}

// One layer's tensors (weights out x in row-major, as the runtime reads them) and its Adam moments.
struct LayerRef {
  int in = 0, out = 0;
  float *w = nullptr, *b = nullptr, *mw = nullptr, *vw = nullptr, *mb = nullptr, *vb = nullptr;
  float *gw = nullptr, *gb = nullptr;  // compute_gradients' outputs
};

// A gradient packet at offset off of a tensor with n valid floats there (n <= kW): with Adam, the
// update of the parameter and its moments; without, the gradient itself.
template <bool Adam>
inline void apply_gradient(const nn::AdamKernel<float>* adam, const Packet& g, Index off, int n, float* p,
                           float* m, float* v, float* gout) {
  if constexpr (Adam) {
    if (n == kW)
      adam->apply(g, p + off, m + off, v + off);
    else
      adam->apply_partial(g, p + off, m + off, v + off, n);
  } else {
    store_n(gout + off, g, n);
  }
}

// Rows [o, o + R) of zT = act(W x + bias), samples [b0, b0 + NV kW); x feature-major with stride ld.
template <int R, int NV>
EIGEN_DONT_INLINE void forward_tile(const LayerRef& L, const float* xT, Index ld, float* zT, int o, int b0,
                                    bool relu) {
  using namespace Eigen::internal;
  Packet acc[R][NV];
  tile<R, NV>(L.w + Index(o) * L.in, L.in, 1, xT + b0, ld, L.in, acc);
  for (int r = 0; r < R; ++r) {
    const Packet bias = pset1<Packet>(L.b[o + r]);
    for (int v = 0; v < NV; ++v) {
      Packet z = padd(acc[r][v], bias);
      if (relu) z = pmax(z, pset1<Packet>(0.0f));
      pstoreu(zT + Index(o + r) * ld + b0 + v * kW, z);
    }
  }
}

template <int NV>
inline void forward_rows(const LayerRef& L, const float* xT, Index ld, float* zT, int o0, int o1, int b0,
                         bool relu) {
  int o = o0;
  for (; o + kFwdRows <= o1; o += kFwdRows) forward_tile<kFwdRows, NV>(L, xT, ld, zT, o, b0, relu);
  with_rows<kFwdRows - 1>(
      o1 - o, [&](auto rows) { forward_tile<decltype(rows)::value, NV>(L, xT, ld, zT, o, b0, relu); });
}

// part[b][i] = sum over o in [o0, o1), in order, of dz[b][o] W[o][i], for samples [b, b + R) and the
// columns of one block starting at i0 (NV packets, `last` valid floats in the last one).
template <int R, int NV, bool Partial>
EIGEN_DONT_INLINE void dx_tile(const LayerRef& L, int o0, int o1, const float* dz, Index ldz, float* part,
                               Index ldp, int b, int i0, int last) {
  Packet acc[R][NV];
  tile<R, NV, Partial>(dz + Index(b) * ldz + o0, ldz, 1, L.w + Index(o0) * L.in + i0, L.in, o1 - o0, acc,
                       last);
  for (int r = 0; r < R; ++r)
    for (int v = 0; v < NV; ++v) Eigen::internal::pstoreu(part + Index(b + r) * ldp + i0 + v * kW, acc[r][v]);
}

template <int NV, bool Partial>
inline void dx_block(const LayerRef& L, int o0, int o1, int B, const float* dz, Index ldz, float* part,
                     Index ldp, int i0, int last) {
  int b = 0;
  for (; b + kBwdRows <= B; b += kBwdRows)
    dx_tile<kBwdRows, NV, Partial>(L, o0, o1, dz, ldz, part, ldp, b, i0, last);
  with_rows<kBwdRows - 1>(B - b, [&](auto rows) {
    dx_tile<decltype(rows)::value, NV, Partial>(L, o0, o1, dz, ldz, part, ldp, b, i0, last);
  });
}

// Weight gradient rows [o, o + R), the NV packets of columns from i0, into out (row stride ldo).
template <int R, int NV>
EIGEN_DONT_INLINE void dw_tile(int B, const float* dz, Index ldz, const float* h, Index ldh, int o, int i0,
                               float* out, Index ldo) {
  Packet acc[R][NV];
  tile<R, NV>(dz + o, 1, ldz, h + i0, ldh, B, acc);
  for (int r = 0; r < R; ++r)
    for (int v = 0; v < NV; ++v) Eigen::internal::pstoreu(out + r * ldo + v * kW, acc[r][v]);
}

// The weight gradient of rows [o0, o1), columns [c0, c1) (c0 on a block boundary), and its update: the
// gradient of a group of rows goes to a scratch (kGroupRows x padded width, in L2), and Adam then streams
// along the group's rows, long runs that the hardware prefetchers follow. (Applying Adam in the product's
// epilogue was slower: its dependent loads wait on L3 in between the multiply-adds.) Out of line, so that
// Adam's constants stay in registers.
template <bool Adam>
EIGEN_DONT_INLINE void dw_update(const LayerRef& L, int B, const float* dz, Index ldz, const float* h,
                                 Index ldh, int o0, int o1, int c0, int c1, float* scratch,
                                 const nn::AdamKernel<float>* adam) {
  const Index lds = round_up(c1 - c0, kBlock);
  for (int g = o0; g < o1; g += kGroupRows) {
    const int g1 = std::min(o1, g + kGroupRows);
    for (int o = g; o < g1; o += kBwdRows) {
      const int rows = std::min(kBwdRows, g1 - o);
      for (int i0 = c0; i0 < c1; i0 += kBlock) {
        float* out = scratch + Index(o - g) * lds + (i0 - c0);
        const bool full = i0 + kBlock <= c1 || ceil_div(c1 - i0, kW) == kNV;
        if (rows == kBwdRows && full)
          dw_tile<kBwdRows, kNV>(B, dz, ldz, h, ldh, o, i0, out, lds);
        else if (full)
          with_rows<kBwdRows - 1>(
              rows, [&](auto r) { dw_tile<decltype(r)::value, kNV>(B, dz, ldz, h, ldh, o, i0, out, lds); });
        else
          with_rows<kBwdRows>(
              rows, [&](auto r) { dw_tile<decltype(r)::value, 1>(B, dz, ldz, h, ldh, o, i0, out, lds); });
      }
    }
    for (int o = g; o < g1; ++o) {
      const Index off = Index(o) * L.in + c0;
      const float* grad = scratch + Index(o - g) * lds;
      if constexpr (Adam)
        adam->run(L.w + off, grad, L.mw + off, L.vw + off, c1 - c0);
      else
        std::memcpy(L.gw + off, grad, sizeof(float) * static_cast<size_t>(c1 - c0));
    }
  }
}

// Bias gradient (column sums of dz, in sample order) of rows [o0, o1), and its update.
template <bool Adam>
inline void bias_rows(const LayerRef& L, int B, const float* dz, Index ldz, int o0, int o1,
                      const nn::AdamKernel<float>* adam) {
  using namespace Eigen::internal;
  for (int o = o0; o < o1; o += kW) {
    Packet s = pset1<Packet>(0.0f);
    for (int b = 0; b < B; ++b) s = padd(s, ploadu<Packet>(dz + Index(b) * ldz + o));
    apply_gradient<Adam>(adam, s, o, std::min(kW, o1 - o), L.b, L.mb, L.vb, L.gb);
  }
}

// dz[b][o] = (h[b][o] > 0) * (p0[b][o] + p1[b][o]) for rows [o0, o1) and samples [0, B) (p1 may be null:
// then p0 alone); p0, p1, h and dz share one layout (stride ld). Loads may run past o1 (inside the
// buffers' slack), stores do not.
inline void combine(const float* p0, const float* p1, const float* h, float* dz, Index ld, int o0, int o1,
                    int B) {
  using namespace Eigen::internal;
  const Packet zero = pset1<Packet>(0.0f);
  for (int b = 0; b < B; ++b)
    for (int o = o0; o < o1; o += kW) {
      const Index off = Index(b) * ld + o;
      Packet g = ploadu<Packet>(p0 + off);
      if (p1) g = padd(g, ploadu<Packet>(p1 + off));
      store_n(dz + off, pand(g, pcmp_lt(zero, ploadu<Packet>(h + off))), std::min(kW, o1 - o));
    }
}

// h[b][o] = zT[o][b] for rows [o0, o1) and samples [0, B), in packet-square blocks where they fit.
// (GCC notes that a vector type's alignment attribute does not follow it into PacketBlock's template
// argument; Eigen's own code does the same, and PacketBlock is only an array of packets.)
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif
template <int N = kW>
inline void to_batch_major(const float* zT, Index ld, float* h, Index ldh, int o0, int o1, int B) {
  int o = o0;
  if constexpr (N > 1) {
    using namespace Eigen::internal;
    for (; o + N <= o1; o += N)
      for (int b0 = 0; b0 < B; b0 += N) {  // ld >= B rounded up to N: the loads stay inside the rows
        PacketBlock<Packet, N> block;
        for (int j = 0; j < N; ++j) block.packet[j] = ploadu<Packet>(zT + Index(o + j) * ld + b0);
        ptranspose(block);
        const int rows = std::min(N, B - b0);
        for (int j = 0; j < rows; ++j) pstoreu(h + Index(b0 + j) * ldh + o, block.packet[j]);
      }
  }
  for (int b = 0; b < B; ++b)
    for (int r = o; r < o1; ++r) h[Index(b) * ldh + r] = zT[Index(r) * ld + b];
}
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

}  // namespace tdgr::learner_detail
