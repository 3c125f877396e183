// The trainer's one thread helper: every item once, and the failure a plain loop would report.
#include <doctest/doctest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "trainer/parallel.hpp"

using namespace tdgr;

TEST_CASE("parallel_for: every item runs exactly once, on any number of threads") {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(37);
    std::atomic<int> max_worker{0};
    parallel_for(hits.size(), threads, [&](size_t i, int w) {
      ++hits[i];
      int seen = max_worker.load();
      while (w > seen && !max_worker.compare_exchange_weak(seen, w)) {
      }
    });
    for (auto& h : hits) CHECK(h.load() == 1);
    CHECK(max_worker.load() < threads);
  }
  parallel_for(0, 4, [](size_t, int) { FAIL("no items, no calls"); });
}

TEST_CASE("parallel_for: rethrows the lowest item that threw and starts no item after it") {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    try {
      parallel_for(1000, threads, [&](size_t i, int) {
        ++ran;
        if (i == 5 || i == 7) throw std::runtime_error("item " + std::to_string(i));
      });
      FAIL("expected a throw");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "item 5");
    }
    CHECK(ran.load() < 1000);
  }
}

TEST_CASE("run_workers: every worker finishes, and the lowest worker's exception wins") {
  std::vector<int> done(4, 0);
  try {
    run_workers(4, [&](int w) {
      done[static_cast<size_t>(w)] = 1;
      if (w >= 2) throw std::runtime_error("worker " + std::to_string(w));
    });
    FAIL("expected a throw");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "worker 2");
  }
  CHECK(done == std::vector<int>{1, 1, 1, 1});
}
