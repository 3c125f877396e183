#include "trainer/learner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

#include "runtime/rng.hpp"

namespace tdgr {
namespace {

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
constexpr int kInitialBatch = 32;   // buffers are sized for this batch at construction
constexpr int kPredictChunk = 256;  // predict() runs larger batches in chunks of this many rows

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

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// A barrier for a fixed set of threads: spins for a short while (a hand-off between running threads
// costs a few hundred nanoseconds), then spins yielding the core to whatever else is runnable on it (on a
// loaded machine, possibly the very thread it waits for), then sleeps on a condition variable so that an
// idle learner's workers use no CPU.
class SpinBarrier {
 public:
  explicit SpinBarrier(int parties) : parties_(parties) {}
  // Only while no thread is inside wait() past its arrival, or to let those waiting now complete it.
  void set_parties(int parties) { parties_ = parties; }

  void wait() {
    const unsigned gen = gen_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) + 1 == parties_) {
      count_.store(0, std::memory_order_relaxed);
      gen_.store(gen + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) {
        std::lock_guard<std::mutex> lock(mu_);
        cv_.notify_all();
      }
      return;
    }
    // Spin, then spin yielding the core (a peer that shares this core gets to run), then sleep.
    const auto t0 = std::chrono::steady_clock::now();
    for (unsigned i = 1;; ++i) {
      if (gen_.load(std::memory_order_acquire) != gen) return;
      if (i % 64 != 0) {
        cpu_relax();
        continue;
      }
      const auto waited = std::chrono::steady_clock::now() - t0;
      if (waited > kSpinYield) break;
      if (waited > kSpin) std::this_thread::yield();
    }
    std::unique_lock<std::mutex> lock(mu_);
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (gen_.load(std::memory_order_seq_cst) == gen) cv_.wait(lock);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  static constexpr std::chrono::microseconds kSpin{5}, kSpinYield{100};
  int parties_;
  alignas(64) std::atomic<int> count_{0};
  alignas(64) std::atomic<unsigned> gen_{0};
  std::atomic<int> sleepers_{0};
  std::mutex mu_;
  std::condition_variable cv_;
};

using Buffer = std::vector<float, Eigen::aligned_allocator<float>>;

}  // namespace

// ---------------------------------------------------------------------------------------------------
// The engine: buffers for a batch capacity, the worker threads, and the step split between them.
//   fT[0], fT[1]  feature-major activations (features x ld_), ping-pong between layers
//   hB[l]         batch-major input of layer l (rows x hld_[l]; hB[0] is the staged input), zero-padded
//   dz[l]         batch-major gradient at layer l's output (rows x hld_[l + 1])
//   part[l%2][p]  part p of dx of layer l (rows x hld_[l]): the sum over part p's rows of W_l
// Every layer's rows are cut into two fixed parts (kParts, in units of kRowUnit rows). With two threads,
// thread p owns part p of every layer: it computes those rows of the forward product, that part of dx
// (all columns, summed over its own rows of W only), and those rows' weight and bias gradients and Adam
// updates. So each thread reads and writes only its own rows of W, m and v, and no weight line ever moves
// between the cores (on this machine one cache line takes ~250 ns from core to core; when dx was shared
// by columns instead, half of every W crossed on each step and the update slowed to half speed). The
// parts of dx meet in dz[l - 1] = ReLU'(part 0 + part 1), which each thread forms for its own rows of
// layer l - 1 at the start of that layer. One thread runs both parts; more than two share each part (by
// column blocks for dx, by rows otherwise) with barriers in between. The results are the same for every
// thread count. One barrier per layer each way; thread 0 computes the loss.
// ---------------------------------------------------------------------------------------------------
class Learner::Engine {
 public:
  explicit Engine(const LearnerConfig& cfg)
      : threads_(cfg.threads), adaptive_(cfg.adaptive_threads), barrier_(cfg.threads) {
    dims_.push_back(cfg.input_dim);
    for (int h : cfg.hidden) dims_.push_back(h);
    dims_.push_back(cfg.output_dim);
    nl_ = static_cast<int>(dims_.size()) - 1;
    refs_.resize(static_cast<size_t>(nl_));
    int widest = 0;
    for (int d : dims_) widest = std::max(widest, d);
    widest_ = widest;
    for (int d : dims_) hld_.push_back(round_up(d, kBlock));
    scratch_.resize(static_cast<size_t>(threads_));
    for (auto& sc : scratch_) sc.assign(static_cast<size_t>(kGroupRows * round_up(widest_, kBlock)), 0.0f);
    reserve(kInitialBatch);
    try {
      for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { worker(t); });
    } catch (...) {  // the workers started so far wait at the start barrier: release them to stop
      barrier_.set_parties(static_cast<int>(workers_.size()) + 1);
      stop();
      throw;
    }
  }

  ~Engine() { stop(); }

  std::vector<LayerRef>& refs() { return refs_; }

  float train(const nn::Matrix<float>& x, const nn::Matrix<float>& target,
              const nn::AdamKernel<float>* adam) {
    const int B = static_cast<int>(x.rows());
    reserve(B);
    B_ = B;
    stage_input(x, B);
    target_ = &target;
    adam_ = adam;
    job_ = Job::train;
    run_job(B);
    return loss_;
  }

  void predict(const nn::Matrix<float>& x, nn::Matrix<float>& y) {
    nn::ensure_shape(y, x.rows(), dims_.back());
    for (Index start = 0; start < x.rows(); start += kPredictChunk) {
      const int B = static_cast<int>(std::min<Index>(kPredictChunk, x.rows() - start));
      reserve(B);
      B_ = B;
      stage_input(x.middleRows(start, B), B);
      job_ = Job::predict;
      run_job(B);
      const float* out = fT_[nl_ % 2].data();
      for (int b = 0; b < B; ++b)
        for (int o = 0; o < dims_.back(); ++o) y(start + b, o) = out[Index(o) * ld_ + b];
    }
  }

  void enable_timing(bool on) { timing_on_ = on; }
  LearnerTiming timing() const { return timing_; }

 private:
  enum class Job { train, predict };
  using Clock = std::chrono::steady_clock;

  void reserve(int batch) {
    if (batch <= cap_) return;
    cap_ = batch;
    ld_ = round_up(batch, kW);
    for (auto& f : fT_) f.assign(static_cast<size_t>(widest_ * ld_), 0.0f);
    hB_.resize(static_cast<size_t>(nl_));
    dz_.resize(static_cast<size_t>(nl_));
    // Every buffer has a packet of slack: row-range kernels load whole packets from any row start.
    for (int l = 0; l < nl_; ++l) {
      hB_[l].assign(static_cast<size_t>(batch * hld_[l] + kW), 0.0f);
      dz_[l].assign(static_cast<size_t>(batch * hld_[l + 1] + kW), 0.0f);
    }
    for (auto& pp : part_)
      for (auto& p : pp) p.assign(static_cast<size_t>(batch * round_up(widest_, kBlock) + kW), 0.0f);
  }

  template <class X>
  void stage_input(const X& x, int B) {
    const int in = dims_[0];
    float* xT = fT_[0].data();
    float* xb = hB_[0].data();
    const Index pad = round_up(B, kW);
    for (int b = 0; b < B; ++b)
      for (int i = 0; i < in; ++i) {
        const float v = x(b, i);
        xT[Index(i) * ld_ + b] = v;
        xb[Index(b) * hld_[0] + i] = v;
      }
    for (int i = 0; i < in; ++i)
      for (Index b = B; b < pad; ++b) xT[Index(i) * ld_ + b] = 0.0f;
  }

  void stop() {
    if (workers_.empty()) return;
    stop_ = true;
    barrier_.wait();
    for (auto& w : workers_) w.join();
    workers_.clear();
  }

  void run_job(int rows) {
    if (workers_.empty()) {
      active_ = 1;
      run(0);
      return;
    }
    ThreadPolicy& policy = policy_[job_ == Job::train ? 0 : 1];
    const int mode = adaptive_ ? policy.choose() : 1;
    const Clock::time_point t0 = adaptive_ ? Clock::now() : Clock::time_point();
    if (mode == 0) {  // the caller alone; the workers stay parked
      active_ = 1;
      run(0);
    } else {
      active_ = threads_;
      barrier_.wait();  // start
      run(0);
      barrier_.wait();  // end: every thread's writes are visible
    }
    if (adaptive_) policy.record(mode, std::chrono::duration<double>(Clock::now() - t0).count() / rows);
  }

  void worker(int tid) {
    for (;;) {
      barrier_.wait();
      if (stop_) return;
      run(tid);
      barrier_.wait();
    }
  }

  void sync() {
    if (active_ > 1) barrier_.wait();
  }

  static std::pair<int, int> share(int n, int tid, int nt) {
    return {static_cast<int>(Index(n) * tid / nt), static_cast<int>(Index(n) * (tid + 1) / nt)};
  }

  void run(int tid) {
    const bool timed = tid == 0 && timing_on_;
    const Clock::time_point t0 = timed ? Clock::now() : Clock::time_point();
    const bool train = job_ == Job::train;
    forward(tid, train);
    if (!train) return;
    if (tid == 0) loss_ = loss();
    sync();
    const Clock::time_point t1 = timed ? Clock::now() : Clock::time_point();
    backward(tid);
    if (timed) {
      const Clock::time_point t2 = Clock::now();
      timing_.forward_s += std::chrono::duration<double>(t1 - t0).count();
      timing_.backward_s += std::chrono::duration<double>(t2 - t1).count();
      ++timing_.steps;
    }
  }

  // What one thread does in a job: with one active thread, both parts of every layer; otherwise part
  // tid % 2, shared by column blocks (dx) or rows (the rest) with the other threads of its parity.
  struct Role {
    int part, sub, subs;
  };
  int roles(int tid, Role (&out)[kParts]) const {
    if (active_ == 1) {
      for (int p = 0; p < kParts; ++p) out[p] = Role{p, 0, 1};
      return kParts;
    }
    const int p = tid % kParts;
    out[0] = Role{p, tid / kParts, (active_ - p + kParts - 1) / kParts};
    return 1;
  }
  // The rows of a layer with `out` rows that a role owns: its part, then its share within the part.
  static std::pair<int, int> rows_of(int out, const Role& r) {
    const auto [u0, u1] = share(ceil_div(out, kRowUnit), r.part, kParts);
    const auto [v0, v1] = share(u1 - u0, r.sub, r.subs);
    return {std::min(out, (u0 + v0) * kRowUnit), std::min(out, (u0 + v1) * kRowUnit)};
  }
  static std::pair<int, int> part_rows(int out, int part) { return rows_of(out, Role{part, 0, 1}); }

  void forward(int tid, bool keep) {
    Role roles_[kParts];
    const int nr = roles(tid, roles_);
    const int B = B_;
    const int packets = ceil_div(B, kW);
    for (int l = 0; l < nl_; ++l) {
      const LayerRef& L = refs_[l];
      const float* xT = fT_[l % 2].data();
      float* zT = fT_[(l + 1) % 2].data();
      const bool relu = l + 1 < nl_;
      for (int r = 0; r < nr; ++r) {
        const auto [o0, o1] = rows_of(L.out, roles_[r]);
        if (o0 >= o1) continue;
        int p = 0;
        for (; p + kNV <= packets; p += kNV) forward_rows<kNV>(L, xT, ld_, zT, o0, o1, p * kW, relu);
        if (p < packets) forward_rows<1>(L, xT, ld_, zT, o0, o1, p * kW, relu);
        // The batch-major copy: the next layer's dW input and this layer's ReLU mask.
        if (keep && relu) to_batch_major(zT, ld_, hB_[l + 1].data(), hld_[l + 1], o0, o1, B);
      }
      sync();
    }
  }

  float loss() {
    const int B = B_, out = dims_.back();
    const float* z = fT_[nl_ % 2].data();
    float* dz = dz_[nl_ - 1].data();
    const Index ldz = hld_[nl_];
    const float n = static_cast<float>(B) * static_cast<float>(out);
    const float scale = 2.0f / n;
    double sum = 0;
    for (int b = 0; b < B; ++b)
      for (int o = 0; o < out; ++o) {
        const float d = z[Index(o) * ld_ + b] - (*target_)(b, o);
        sum += double(d) * d;
        dz[Index(b) * ldz + o] = d * scale;
      }
    return static_cast<float>(sum / n);
  }

  void backward(int tid) {
    if (adam_)
      backward<true>(tid);
    else
      backward<false>(tid);
  }

  // dz_l for the role's rows of layer l, from the parts of dx of layer l + 1.
  void combine_rows(int l, const Role& r) {
    const int next_out = refs_[l + 1].out;
    const auto [a0, a1] = part_rows(next_out, 0);
    const auto [b0, b1] = part_rows(next_out, 1);
    const float* p0 = a0 < a1 ? part_[(l + 1) % 2][0].data() : nullptr;
    const float* p1 = b0 < b1 ? part_[(l + 1) % 2][1].data() : nullptr;
    if (!p0) std::swap(p0, p1);
    const auto [o0, o1] = rows_of(refs_[l].out, r);
    if (o0 < o1) combine(p0, p1, hB_[l + 1].data(), dz_[l].data(), hld_[l + 1], o0, o1, B_);
  }

  // The role's part of dx of layer l >= 1: the sum over its part's rows of W_l, for its column blocks.
  void dx_part(int l, const Role& r) {
    const LayerRef& L = refs_[l];
    const auto [o0, o1] = part_rows(L.out, r.part);
    if (o0 >= o1) return;
    const int B = B_;
    const float* dz = dz_[l].data();
    const Index ldz = hld_[l + 1];
    float* part = part_[l % 2][r.part].data();
    const Index ldp = hld_[l];
    const auto [j0, j1] = share(ceil_div(L.in, kBlock), r.sub, r.subs);
    for (int j = j0; j < j1; ++j) {
      const int i0 = j * kBlock;
      const int cols = std::min(kBlock, L.in - i0);
      if (cols == kBlock) {
        dx_block<kNV, false>(L, o0, o1, B, dz, ldz, part, ldp, i0, kW);
      } else {
        const int nv = ceil_div(cols, kW), last = cols - (nv - 1) * kW;
        if (nv == kNV)
          dx_block<kNV, true>(L, o0, o1, B, dz, ldz, part, ldp, i0, last);
        else if (last == kW)
          dx_block<1, false>(L, o0, o1, B, dz, ldz, part, ldp, i0, last);
        else
          dx_block<1, true>(L, o0, o1, B, dz, ldz, part, ldp, i0, last);
      }
    }
  }

  // Gradient and update of the role's rows of layer l (weights and bias).
  template <bool Adam>
  void update(int tid, int l, const Role& r, const nn::AdamKernel<float>* adam) {
    const LayerRef& L = refs_[l];
    const auto [o0, o1] = rows_of(L.out, r);
    if (o0 >= o1) return;
    const float* dz = dz_[l].data();
    const Index ldz = hld_[l + 1];
    bias_rows<Adam>(L, B_, dz, ldz, o0, o1, adam);
    dw_update<Adam>(L, B_, dz, ldz, hB_[l].data(), hld_[l], o0, o1, 0, L.in, scratch_[tid].data(), adam);
  }

  // Per layer, from the last: dz_l (from the parts of dx of layer l + 1), then this thread's part of dx of
  // layer l, then the gradient and update of its rows of layer l; a barrier, and the next layer. With
  // two threads each touches only its own rows of W, m and v; threads that share a part (more than two)
  // need barriers in between.
  template <bool Adam>
  void backward(int tid) {
    const nn::AdamKernel<float> adam = adam_ ? *adam_ : nn::AdamKernel<float>(nn::AdamStep<float>{});
    Role roles_[kParts];
    const int nr = roles(tid, roles_);
    const bool siblings = active_ > kParts;
    for (int l = nl_ - 1; l >= 0; --l) {
      if (l + 1 < nl_) {
        for (int r = 0; r < nr; ++r) combine_rows(l, roles_[r]);
        if (siblings) sync();
      }
      if (l > 0) {
        for (int r = 0; r < nr; ++r) dx_part(l, roles_[r]);
        if (siblings) sync();
      }
      for (int r = 0; r < nr; ++r) update<Adam>(tid, l, roles_[r], &adam);
      if (l > 0) sync();
    }
  }

  // Chooses, for each job, between all the threads and the caller's alone, whichever has been faster
  // lately (the results are the same either way): on a machine whose cores are busy with other work, a
  // worker that must wait for a core costs more than it brings.
  struct ThreadPolicy {
    static constexpr unsigned kExplore = 16;  // one job in this many tries the other way
    double seconds_per_row[2] = {0, 0};       // [0]: caller alone, [1]: all threads (0: not measured)
    unsigned jobs = 0;
    int choose() {
      ++jobs;
      if (seconds_per_row[1] == 0) return 1;
      if (seconds_per_row[0] == 0) return 0;
      const int best = seconds_per_row[1] <= seconds_per_row[0] ? 1 : 0;
      return jobs % kExplore == 0 ? 1 - best : best;
    }
    void record(int mode, double s) {
      double& e = seconds_per_row[mode];
      e = e == 0 ? s : 0.875 * e + 0.125 * std::min(s, 4 * e);  // a preempted job moves it only so far
    }
  };

  const int threads_;
  const bool adaptive_;
  int active_ = 1;  // threads taking part in the current job
  ThreadPolicy policy_[2];
  SpinBarrier barrier_;
  std::vector<std::thread> workers_;
  bool stop_ = false;

  std::vector<int> dims_;
  std::vector<Index> hld_;
  int nl_ = 0, widest_ = 0;
  int cap_ = 0;
  Index ld_ = 0;
  Buffer fT_[2];
  std::vector<Buffer> hB_, dz_;
  std::vector<Buffer> scratch_;  // per thread: a group of rows of weight gradients
  Buffer part_[2][kParts];       // the parts of dx, for layers of even and odd index

  // The job, written by the calling thread before the start barrier.
  std::vector<LayerRef> refs_;
  Job job_ = Job::train;
  int B_ = 0;
  const nn::Matrix<float>* target_ = nullptr;
  const nn::AdamKernel<float>* adam_ = nullptr;  // null: write the gradients
  float loss_ = 0;

  bool timing_on_ = false;
  LearnerTiming timing_;
};

Learner::Learner(const LearnerConfig& cfg, std::uint64_t seed) : cfg_(cfg) {
  if (static_cast<int>(cfg.hidden.size()) + 1 > kMaxMlpLayers)
    throw std::runtime_error("learner: at most " + std::to_string(kMaxMlpLayers - 1) + " hidden layers");
  if (cfg.threads < 1 || cfg.threads > 64) throw std::runtime_error("learner: threads must be in 1..64");
  if (cfg.input_dim < 1 || cfg.output_dim < 1)
    throw std::runtime_error("learner: dimensions must be positive");
  int in = cfg.input_dim;
  for (size_t i = 0; i <= cfg.hidden.size(); ++i) {
    const int out = i < cfg.hidden.size() ? cfg.hidden[i] : cfg.output_dim;
    if (out < 1) throw std::runtime_error("learner: dimensions must be positive");
    layers_.emplace_back(in, out, "fc" + std::to_string(i));
    in = out;
  }
  engine_ = std::make_unique<Engine>(cfg_);
  reset(seed);
}

Learner::~Learner() = default;

void Learner::reset(std::uint64_t seed) {
  Rng rng(derive_seed(seed, "learner/init"));
  for (auto& l : layers_) l.init(rng);
  adam_ = nn::Adam<float>(params(), nn::AdamConfig{cfg_.lr, 0.9, 0.999, 1e-8});
}

nn::ParamList<float> Learner::params() {
  nn::ParamList<float> ps;
  for (auto& l : layers_)
    for (auto* p : l.params()) ps.push_back(p);
  return ps;
}

long long Learner::num_params() { return nn::count_params(params()); }

void Learner::enable_timing(bool on) { engine_->enable_timing(on); }
LearnerTiming Learner::timing() const { return engine_->timing(); }

float Learner::step(const nn::Matrix<float>& x, const nn::Matrix<float>& target, bool update) {
  if (x.rows() < 1 || x.cols() != cfg_.input_dim || target.rows() != x.rows() ||
      target.cols() != cfg_.output_dim)
    throw std::runtime_error("learner: a batch needs rows x " + std::to_string(cfg_.input_dim) +
                             " inputs and as many rows x " + std::to_string(cfg_.output_dim) + " targets");
  // Pointers are taken on every step: a checkpoint restore may have replaced any of these tensors.
  std::vector<LayerRef>& refs = engine_->refs();
  std::vector<nn::Matrix<float>>& m = adam_.first_moments();
  std::vector<nn::Matrix<float>>& v = adam_.second_moments();
  for (size_t l = 0; l < layers_.size(); ++l) {
    nn::Linear<float>& layer = layers_[l];
    LayerRef& r = refs[l];
    r.in = layer.in();
    r.out = layer.out();
    r.w = layer.weight.value.data();
    r.b = layer.bias.value.data();
    r.gw = layer.weight.grad.data();
    r.gb = layer.bias.grad.data();
    r.mw = m[2 * l].data();
    r.vw = v[2 * l].data();
    r.mb = m[2 * l + 1].data();
    r.vb = v[2 * l + 1].data();
  }
  if (!update) return engine_->train(x, target, nullptr);
  const nn::AdamKernel<float> kernel(adam_.begin_step());
  return engine_->train(x, target, &kernel);
}

float Learner::train_step(const nn::Matrix<float>& x, const nn::Matrix<float>& target) {
  return step(x, target, true);
}

float Learner::compute_gradients(const nn::Matrix<float>& x, const nn::Matrix<float>& target) {
  return step(x, target, false);
}

void Learner::predict(const nn::Matrix<float>& x, nn::Matrix<float>& y) {
  if (x.cols() != cfg_.input_dim)
    throw std::runtime_error("learner: predict needs " + std::to_string(cfg_.input_dim) + " inputs per row");
  std::vector<LayerRef>& refs = engine_->refs();
  for (size_t l = 0; l < layers_.size(); ++l) {
    refs[l].in = layers_[l].in();
    refs[l].out = layers_[l].out();
    refs[l].w = layers_[l].weight.value.data();
    refs[l].b = layers_[l].bias.value.data();
  }
  if (x.rows() == 0) {
    nn::ensure_shape(y, 0, cfg_.output_dim);
    return;
  }
  engine_->predict(x, y);
}

MlpView Learner::view() const {
  MlpView v;
  v.num_layers = static_cast<int>(layers_.size());
  for (size_t i = 0; i < layers_.size(); ++i) {
    DenseLayerView& d = v.layers[i];
    d.in = layers_[i].in();
    d.out = layers_[i].out();
    d.weight = layers_[i].weight.value.data();
    d.bias = layers_[i].bias.value.data();
    d.activation = i + 1 < layers_.size() ? Activation::relu : Activation::none;
  }
  return v;
}

}  // namespace tdgr
