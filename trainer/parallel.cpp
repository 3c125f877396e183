#include "trainer/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace tdgr {

void run_workers(int workers, const std::function<void(int worker)>& body) {
  const int n = std::max(1, workers);
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  auto guarded = [&](int w) {
    try {
      body(w);
    } catch (...) {
      errors[static_cast<size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < n; ++w) threads.emplace_back(guarded, w);
  guarded(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t item, int worker)>& body) {
  if (n == 0) return;
  const int workers =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), n));
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::size_t error_item = n;
  std::exception_ptr error;
  run_workers(workers, [&](int w) {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        body(i, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_item) {
          error_item = i;
          error = std::current_exception();
        }
        next = n;  // items already handed out finish; no new ones start
      }
    }
  });
  if (error) std::rethrow_exception(error);
}

}  // namespace tdgr
