#pragma once
// The learner's engine: buffers, worker threads and the split of a step between them. Private to
// trainer/learner.cpp, which holds the Learner API around it.
#ifndef TDGR_LEARNER_INTERNAL
#error "private to trainer/learner.cpp"
#endif
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "trainer/faster_of_two.hpp"
#include "trainer/learner.hpp"
#include "trainer/learner/kernels.hpp"
#include "trainer/learner/spin_barrier.hpp"

namespace tdgr {
namespace learner_detail {
using Buffer = std::vector<float, Eigen::aligned_allocator<float>>;
}  // namespace learner_detail
// The engine is written in the kernels' terms; this header has one reader (the guard above).
using namespace learner_detail;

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

  // Rows [first, first + count) of x into the same rows of y (shaped by the caller), in chunks counted
  // from `first`: the rows get the arithmetic they would get as a matrix of their own.
  void predict_rows(const nn::Matrix<float>& x, Index first, Index count, nn::Matrix<float>& y) {
    for (Index start = first; start < first + count; start += kPredictChunk) {
      const int B = static_cast<int>(std::min<Index>(kPredictChunk, first + count - start));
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
    // all the threads (the second way) or the caller's alone, whichever has been faster lately: on a
    // machine whose cores are busy with other work, a worker that must wait for a core costs more than
    // it brings
    FasterOfTwo& policy = policy_[job_ == Job::train ? 0 : 1];
    const int mode = adaptive_ ? (policy.choose_second() ? 1 : 0) : 1;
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
    if (adaptive_) policy.record(mode == 1, std::chrono::duration<double>(Clock::now() - t0).count() / rows);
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

  const int threads_;
  const bool adaptive_;
  int active_ = 1;         // threads taking part in the current job
  FasterOfTwo policy_[2];  // [0] training steps, [1] predictions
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

}  // namespace tdgr
