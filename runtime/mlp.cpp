#include "tdgr/mlp.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#if defined(__AVX512VNNI__) && defined(__AVX512BW__)
#include <immintrin.h>
#define TDGR_INT8_VNNI 1
#elif defined(__ARM_FEATURE_DOTPROD)
#include <arm_neon.h>
#define TDGR_INT8_DOTPROD 1
#endif

// Two kernels for the products y = W x (W row-major, x contiguous), chosen at build time:
//
// - by default, Eigen's matrix-vector kernel, called the way the expression `y.noalias() = W * x` calls it
//   (Eigen 3.4, ProductEvaluators.h generic_product_impl<..., GemvProduct> and GeneralProduct.h
//   gemv_dense_selector<OnTheRight, RowMajor, true>): y set to zero, then the kernel with alpha 1, or a
//   dot product for a single row. The expression's wrapper is left out because it also holds a path that
//   copies a strided x into a temporary, which references Eigen's aligned_malloc (never taken for a
//   contiguous x, but referenced all the same), and the runtime core must not reference the heap at all
//   (tests/heapfree checks its symbols). Same kernel, same arguments: bit-identical to the expression
//   (tests/core/test_core_mlp.cpp). Its order of additions follows the target's vector width, so targets
//   differ in the last bits (a 49 -> 512 x 4 -> 4 policy: up to ~6e-6 between x86-64 and aarch64);
//
// - with TDGR_PORTABLE_MLP (CMake option of that name), one fixed order on every target: each dot
//   product in 16 lanes (lane j sums columns j, j + 16, ... in order), the lanes added pairwise (8, 4, 2,
//   1), then the columns past the last multiple of 16 in order; every multiply and add rounded on its own
//   (the core is compiled with -ffp-contract=off), four rows at a time. The same bits on x86-64 (with or
//   without -march=native), aarch64 and 32-bit Arm, at 1.1 to 1.3 times the Eigen kernel's time; tanh
//   goes through the C library's tanhf.
//
// A layer with an owner mask (PackNet) always runs the fixed order, with every weight owned above the
// task's limit read as zero: the same code on the trainer's evaluation and the runtime's loop.
#if !defined(TDGR_PORTABLE_MLP)
static_assert(EIGEN_VERSION_AT_LEAST(3, 4, 0), "mlp.cpp calls Eigen 3.4's internal matrix-vector kernel");
#endif

namespace tdgr {

namespace {

using Index = Eigen::Index;
using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::Map<Eigen::VectorXf>;
using ConstVector = Eigen::Map<const Eigen::VectorXf>;

constexpr int kLanes = 16;

// The fixed order's dot product, for any weight source: w(i) is column i's weight of the row.
template <class Weight>
float finish_dot(float* acc, const Weight& w, const float* x, Index full, Index cols) {
  for (int half = kLanes / 2; half >= 1; half /= 2)
    for (int j = 0; j < half; ++j) acc[j] = acc[j] + acc[j + half];
  float sum = acc[0];
  for (Index i = full; i < cols; ++i) sum = sum + w(i) * x[i];
  return sum;
}

// y[0, rows) = W x, W rows x cols row-major, in the fixed order above; row(r) gives row r's weight
// source (the plain weights, or the weights under an owner mask).
template <class RowWeights>
void matrix_vector_fixed_order(const RowWeights& row, const float* x, float* y, Index rows, Index cols) {
  const Index full = cols / kLanes * kLanes;
  Index r = 0;
  for (; r + 4 <= rows; r += 4) {
    const auto w0 = row(r), w1 = row(r + 1), w2 = row(r + 2), w3 = row(r + 3);
    float a0[kLanes] = {}, a1[kLanes] = {}, a2[kLanes] = {}, a3[kLanes] = {};
    for (Index i = 0; i < full; i += kLanes)
      for (int j = 0; j < kLanes; ++j) {
        const float xv = x[i + j];
        a0[j] = a0[j] + w0(i + j) * xv;
        a1[j] = a1[j] + w1(i + j) * xv;
        a2[j] = a2[j] + w2(i + j) * xv;
        a3[j] = a3[j] + w3(i + j) * xv;
      }
    y[r] = finish_dot(a0, w0, x, full, cols);
    y[r + 1] = finish_dot(a1, w1, x, full, cols);
    y[r + 2] = finish_dot(a2, w2, x, full, cols);
    y[r + 3] = finish_dot(a3, w3, x, full, cols);
  }
  for (; r < rows; ++r) {
    const auto wr = row(r);
    float acc[kLanes] = {};
    for (Index i = 0; i < full; i += kLanes)
      for (int j = 0; j < kLanes; ++j) acc[j] = acc[j] + wr(i + j) * x[i + j];
    y[r] = finish_dot(acc, wr, x, full, cols);
  }
}

struct PlainRow {
  const float* w;
  float operator()(Index i) const { return w[i]; }
};
struct MaskedRow {
  const float* w;
  const std::uint8_t* owner;
  int limit;
  float operator()(Index i) const { return owner[i] <= limit ? w[i] : 0.0f; }
};

// The product of a masked layer: weights owned above owner_limit count as zero. The same additions as
// matrix_vector_fixed_order over MaskedRow, but each row's masked weights are first written to a small
// buffer a chunk at a time, so that both loops vectorise (the select inside the product does not: 8 to 11
// times slower). A 49 -> 512 x 4 -> 4 forward on this machine: 123 us masked against 48 plain with
// -march=native, 156 against 59 without (tdgr_bench_policy prints both).
void masked_matrix_vector(const float* w, const std::uint8_t* owner, int owner_limit, const float* x,
                          float* y, Index rows, Index cols) {
  constexpr Index kChunk = 256;  // a multiple of kLanes
  const Index full = cols / kLanes * kLanes;
  alignas(64) float wm[4][kChunk];
  const int limit = owner_limit;
  auto mask_chunk = [&](Index row, Index from, Index len, float* out) {
    const float* wr = w + row * cols + from;
    const std::uint8_t* o = owner + row * cols + from;
    // As integers (a weight's bits and-ed with an all-ones or all-zeros word): this form vectorises
    // without AVX too. A kept weight is unchanged; a dropped one becomes +0.0f.
    // (may_alias: GCC's and Clang's sanctioned way to read a float's bits through another type.)
    using Bits = std::uint32_t __attribute__((may_alias));
    Bits* bits = reinterpret_cast<Bits*>(out);
    const Bits* wb = reinterpret_cast<const Bits*>(wr);
    for (Index i = 0; i < len; ++i) bits[i] = wb[i] & (0u - static_cast<std::uint32_t>(o[i] <= limit));
  };
  Index r = 0;
  for (; r + 4 <= rows; r += 4) {
    float a0[kLanes] = {}, a1[kLanes] = {}, a2[kLanes] = {}, a3[kLanes] = {};
    for (Index c0 = 0; c0 < full; c0 += kChunk) {
      const Index len = std::min(kChunk, full - c0);
      for (int k = 0; k < 4; ++k) mask_chunk(r + k, c0, len, wm[k]);
      for (Index i = 0; i < len; i += kLanes)
        for (int j = 0; j < kLanes; ++j) {
          const float xv = x[c0 + i + j];
          a0[j] = a0[j] + wm[0][i + j] * xv;
          a1[j] = a1[j] + wm[1][i + j] * xv;
          a2[j] = a2[j] + wm[2][i + j] * xv;
          a3[j] = a3[j] + wm[3][i + j] * xv;
        }
    }
    y[r] = finish_dot(a0, MaskedRow{w + r * cols, owner + r * cols, limit}, x, full, cols);
    y[r + 1] = finish_dot(a1, MaskedRow{w + (r + 1) * cols, owner + (r + 1) * cols, limit}, x, full, cols);
    y[r + 2] = finish_dot(a2, MaskedRow{w + (r + 2) * cols, owner + (r + 2) * cols, limit}, x, full, cols);
    y[r + 3] = finish_dot(a3, MaskedRow{w + (r + 3) * cols, owner + (r + 3) * cols, limit}, x, full, cols);
  }
  for (; r < rows; ++r) {
    float acc[kLanes] = {};
    for (Index c0 = 0; c0 < full; c0 += kChunk) {
      const Index len = std::min(kChunk, full - c0);
      mask_chunk(r, c0, len, wm[0]);
      for (Index i = 0; i < len; i += kLanes)
        for (int j = 0; j < kLanes; ++j) acc[j] = acc[j] + wm[0][i + j] * x[c0 + i + j];
    }
    y[r] = finish_dot(acc, MaskedRow{w + r * cols, owner + r * cols, limit}, x, full, cols);
  }
}

#if defined(TDGR_PORTABLE_MLP)

void matrix_vector(const float* w, const float* x, float* y, Index rows, Index cols) {
  matrix_vector_fixed_order([&](Index r) { return PlainRow{w + r * cols}; }, x, y, rows, cols);
}

void apply_tanh(Vector& out) {
  for (Index i = 0; i < out.size(); ++i) out[i] = std::tanh(out[i]);
}

#else

// y[0, rows) = W x, W rows x cols row-major (4-byte alignment is enough: the kernel loads unaligned).
void matrix_vector(const float* w, const float* x, float* y, Index rows, Index cols) {
  Vector out(y, rows);
  out.setZero();
  if (rows == 1) {
    Eigen::Map<const RowMajor> wm(w, rows, cols);
    out.coeffRef(0) += 1.0f * wm.row(0).conjugate().dot(ConstVector(x, cols).col(0));
    return;
  }
  using LhsMapper = Eigen::internal::const_blas_data_mapper<float, Index, Eigen::RowMajor>;
  using RhsMapper = Eigen::internal::const_blas_data_mapper<float, Index, Eigen::ColMajor>;
  Eigen::internal::general_matrix_vector_product<Index, float, LhsMapper, Eigen::RowMajor, false, float,
                                                 RhsMapper, false>::run(rows, cols, LhsMapper(w, cols),
                                                                        RhsMapper(x, 1), y, 1, 1.0f);
}

void apply_tanh(Vector& out) { out = out.array().tanh(); }

#endif

}  // namespace

// The int8 layers (DenseLayerView::quantized): exact integer dot products, so every kernel below gives
// the same int32 sums and the float arithmetic around them is one fixed order.
namespace {

// x's one symmetric scale: xq[j] = round(x[j] * 127 / max|x|), rounded half away from zero, in -127 .. 127.
// Returns max|x| / 127 (0 when x is all zeros, xq then too) and *sum the sum of xq.
float quantize_input(const float* x, std::int8_t* xq, int n, std::int32_t* sum) {
  float amax = 0.0f;
  for (int j = 0; j < n; ++j) amax = std::max(amax, std::fabs(x[j]));
  *sum = 0;
  if (!(amax > 0.0f)) {  // all zeros (a non-finite input never reaches here: it stays non-finite below)
    for (int j = 0; j < n; ++j) xq[j] = 0;
    return 0.0f;
  }
  const float inv = 127.0f / amax;
  for (int j = 0; j < n; ++j) {
    const float v = x[j] * inv;
    int q = static_cast<int>(v >= 0.0f ? v + 0.5f : v - 0.5f);
    q = std::min(127, std::max(-127, q));
    xq[j] = static_cast<std::int8_t>(q);
    *sum += q;
  }
  return amax / 127.0f;
}

#if defined(TDGR_INT8_VNNI)
// sum w[i] * x[i] with vpdpbusd (unsigned x signed bytes): w + 128 (w xor 0x80) times x, then
// 128 * sum(x) taken off. Exact: |sum| <= 255 * 127 * 65536 < 2^31.
std::int32_t dot_i8(const std::int8_t* w, const std::int8_t* x, int n, std::int32_t x_sum) {
  const __m512i flip = _mm512_set1_epi8(static_cast<char>(0x80));
  __m512i acc = _mm512_setzero_si512();
  int j = 0;
  for (; j + 64 <= n; j += 64) {
    const __m512i wv = _mm512_xor_si512(_mm512_loadu_si512(w + j), flip);
    acc = _mm512_dpbusd_epi32(acc, wv, _mm512_loadu_si512(x + j));
  }
  if (j < n) {  // masked-off x bytes are 0, so their (w + 128) * 0 adds nothing
    const __mmask64 m = (~0ull) >> (64 - (n - j));
    const __m512i wv = _mm512_xor_si512(_mm512_maskz_loadu_epi8(m, w + j), flip);
    acc = _mm512_dpbusd_epi32(acc, wv, _mm512_maskz_loadu_epi8(m, x + j));
  }
  return _mm512_reduce_add_epi32(acc) - 128 * x_sum;
}
#elif defined(TDGR_INT8_DOTPROD)
// sum w[i] * x[i] with the Armv8.2 dot product (sdot: four int8 x int8 products into each int32 lane),
// the tail in a plain loop. Exact, as above.
std::int32_t dot_i8(const std::int8_t* w, const std::int8_t* x, int n, std::int32_t) {
  int32x4_t acc = vdupq_n_s32(0);
  int j = 0;
  for (; j + 16 <= n; j += 16) acc = vdotq_s32(acc, vld1q_s8(w + j), vld1q_s8(x + j));
  std::int32_t sum = vaddvq_s32(acc);
  for (; j < n; ++j) sum += static_cast<std::int32_t>(w[j]) * static_cast<std::int32_t>(x[j]);
  return sum;
}
#else
std::int32_t dot_i8(const std::int8_t* w, const std::int8_t* x, int n, std::int32_t) {
  std::int32_t acc = 0;
  for (int j = 0; j < n; ++j) acc += static_cast<std::int32_t>(w[j]) * static_cast<std::int32_t>(x[j]);
  return acc;
}
#endif

void quantized_matrix_vector(const DenseLayerView& l, const float* x, float* y, std::int8_t* xq) {
  std::int32_t x_sum = 0;
  const float x_scale = quantize_input(x, xq, l.in, &x_sum);
  bool finite = true;  // a non-finite input gives a non-finite output, as the float kernel's would
  for (int j = 0; j < l.in; ++j) finite = finite && std::isfinite(x[j]);
  for (int r = 0; r < l.out; ++r) {
    const std::int32_t acc = dot_i8(l.weight_q + static_cast<std::size_t>(r) * l.in, xq, l.in, x_sum);
    y[r] = finite ? static_cast<float>(acc) * (x_scale * l.weight_scale[r])
                  : std::numeric_limits<float>::quiet_NaN();
  }
}

// Bytes of int8 input the widest int8 layer needs, in floats.
std::size_t quantized_input_floats(const MlpView& view) {
  int widest = 0;
  for (int i = 0; i < view.num_layers; ++i)
    if (view.layers[i].quantized()) widest = std::max(widest, view.layers[i].in);
  return (static_cast<std::size_t>(widest) + sizeof(float) - 1) / sizeof(float);
}

int widest_hidden(const MlpView& view) {
  int widest = 0;
  for (int i = 0; i + 1 < view.num_layers; ++i) widest = std::max(widest, view.layers[i].out);
  return widest;
}

}  // namespace

std::size_t MlpView::scratch_floats() const {
  return 2 * static_cast<std::size_t>(widest_hidden(*this)) + quantized_input_floats(*this);
}

void mlp_forward(const MlpView& view, const float* input, float* output, float* scratch, int owner_limit) {
  const std::size_t half = static_cast<std::size_t>(widest_hidden(view));
  auto* xq = reinterpret_cast<std::int8_t*>(scratch + 2 * half);
  const float* x = input;
  for (int i = 0; i < view.num_layers; ++i) {
    const DenseLayerView& l = view.layers[i];
    float* y = (i + 1 == view.num_layers) ? output : scratch + (i % 2) * half;
    Vector out(y, l.out);
    if (l.quantized())
      quantized_matrix_vector(l, x, y, xq);
    else if (l.owner)
      masked_matrix_vector(l.weight, l.owner, owner_limit, x, y, l.out, l.in);
    else
      matrix_vector(l.weight, x, y, l.out, l.in);
    out += ConstVector(l.bias, l.out);
    switch (l.activation) {
      case Activation::relu:
        out = out.cwiseMax(0.0f);
        break;
      case Activation::tanh:
        apply_tanh(out);
        break;
      case Activation::none:
        break;
    }
    x = y;
  }
}

namespace {
unsigned touch_lines(const void* p, std::size_t bytes) {
  if (!p) return 0;
  const volatile unsigned char* b = static_cast<const unsigned char*>(p);
  unsigned sum = 0;
  for (std::size_t i = 0; i < bytes; i += 64) sum += b[i];
  return sum;
}
}  // namespace

unsigned mlp_touch(const MlpView& view) {
  unsigned sum = 0;
  for (int l = 0; l < view.num_layers; ++l) {
    const DenseLayerView& d = view.layers[l];
    const std::size_t n = static_cast<std::size_t>(d.in) * static_cast<std::size_t>(d.out);
    sum += touch_lines(d.weight, n * sizeof(float));
    sum += touch_lines(d.weight_q, n);
    sum += touch_lines(d.weight_scale, static_cast<std::size_t>(d.out) * sizeof(float));
    sum += touch_lines(d.owner, n);
    sum += touch_lines(d.bias, static_cast<std::size_t>(d.out) * sizeof(float));
  }
  return sum;
}

}  // namespace tdgr
