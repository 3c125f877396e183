#pragma once
// The barrier the learner's threads meet at, once per layer each way. Private to trainer/learner.cpp.
#ifndef TDGR_LEARNER_INTERNAL
#error "private to trainer/learner.cpp"
#endif
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace tdgr::learner_detail {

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

}  // namespace tdgr::learner_detail
