#include "trainer/thread_team.hpp"

#include <algorithm>
#include <chrono>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace tdgr {
namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// How long a worker spins for the next section before it sleeps: long enough to bridge the gaps inside a
// training step (microseconds), short enough that a team left alone goes quiet at once.
constexpr auto kSpin = std::chrono::microseconds(200);

thread_local ThreadTeam* tls_team = nullptr;

constexpr int kCountBits = 16;  // epoch_ = section number << kCountBits | participants
constexpr std::uint64_t kCountMask = (std::uint64_t{1} << kCountBits) - 1;

}  // namespace

ThreadTeam::ThreadTeam(int threads) {
  const int n = std::clamp(threads, 1, static_cast<int>(kCountMask));
  errors_.resize(static_cast<size_t>(n));
  active_.store(n);
  workers_.reserve(static_cast<size_t>(n - 1));
  for (int w = 1; w < n; ++w) workers_.emplace_back([this, w] { worker_loop(w); });
}

ThreadTeam::~ThreadTeam() {
  stop_.store(true, std::memory_order_seq_cst);
  epoch_.fetch_add(std::uint64_t{1} << kCountBits, std::memory_order_seq_cst);
  {
    std::lock_guard<std::mutex> lock(mu_);
    cv_.notify_all();
  }
  for (std::thread& t : workers_) t.join();
}

void ThreadTeam::set_active(int n) { active_.store(std::clamp(n, 1, size()), std::memory_order_relaxed); }

void ThreadTeam::run_parts(int w, int n) {
  try {
    for (int p = w; p < parts_; p += n) body_(ctx_, p);
  } catch (...) {
    errors_[static_cast<size_t>(w)] = std::current_exception();
  }
}

void ThreadTeam::run_erased(int parts, Body body, void* ctx) {
  const int n = std::min(active(), parts);
  if (n <= 1) {
    for (int p = 0; p < parts; ++p) body(ctx, p);
    return;
  }
  shared_sections_.fetch_add(1, std::memory_order_relaxed);
  body_ = body;
  ctx_ = ctx;
  parts_ = parts;
  finished_.store(0, std::memory_order_relaxed);
  // A new section number with its participant count in one word, so that a worker that lags behind a
  // section it was not part of reads the count of the section it sees; publishes the fields above.
  const std::uint64_t seq = (epoch_.load(std::memory_order_relaxed) >> kCountBits) + 1;
  epoch_.store((seq << kCountBits) | static_cast<std::uint64_t>(n), std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) > 0) {
    std::lock_guard<std::mutex> lock(mu_);
    cv_.notify_all();
  }
  run_parts(0, n);
  while (finished_.load(std::memory_order_acquire) != n - 1) cpu_relax();
  for (int w = 0; w < n; ++w) {
    std::exception_ptr& e = errors_[static_cast<size_t>(w)];
    if (e) {
      std::exception_ptr first = e;
      for (std::exception_ptr& x : errors_) x = nullptr;
      std::rethrow_exception(first);
    }
  }
}

void ThreadTeam::worker_loop(int w) {
  std::uint64_t seen = 0;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t now;
    for (unsigned i = 1; (now = epoch_.load(std::memory_order_acquire)) == seen; ++i) {
      if (i % 256 != 0) {
        cpu_relax();
        continue;
      }
      if (std::chrono::steady_clock::now() - t0 < kSpin) continue;
      std::unique_lock<std::mutex> lock(mu_);
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      cv_.wait(lock, [&] { return epoch_.load(std::memory_order_seq_cst) != seen; });
      sleepers_.fetch_sub(1, std::memory_order_seq_cst);
    }
    seen = now;
    if (stop_.load(std::memory_order_acquire)) return;
    const int n = static_cast<int>(now & kCountMask);
    if (w >= n) continue;  // not needed for this section
    run_parts(w, n);
    finished_.fetch_add(1, std::memory_order_release);
  }
}

ThreadTeam* active_team() { return tls_team; }

TeamScope::TeamScope(ThreadTeam* team) : previous_(tls_team) { tls_team = team; }
TeamScope::~TeamScope() { tls_team = previous_; }

}  // namespace tdgr
