#pragma once
// A fork-join team for the short, frequent parallel sections of one training step (the generator's
// matrix products and element-wise layers: tens of microseconds each, hundreds a step), where
// run_workers' thread start-up would cost more than the work. The caller's thread is worker 0; workers
// 1 .. size() - 1 are created once and wait between sections, spinning for a little while (the next
// section of a step follows within microseconds) and then sleeping, so a team that is not in use costs no
// CPU.
//
// run(parts, f) calls f(part) for every part in [0, parts) on the active workers, part p on worker
// p % active. Results are bit-identical for every number of active workers as long as each part writes
// its own outputs and its arithmetic depends only on the part; callers fix their split for that (see
// trainer/nn/team_product.hpp). set_active() may be called from any thread at any time: it takes effect
// at the next section, which is how a stage hands the learner's thread to the generator once the learner
// is done.
//
// The team active on a thread (TeamScope) is how a network's layers find it without each of them
// holding a pointer: a layer asks active_team(), and with no scope (tests, sampling clones) runs alone.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace tdgr {

class ThreadTeam {
 public:
  // threads >= 1: the most workers a section may use, the caller's included. Starts with all active.
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  void set_active(int n);  // clamped to [1, size()]
  int active() const { return active_.load(std::memory_order_relaxed); }
  // Sections that ran on more than one worker so far (tests check that work was in fact shared).
  long long shared_sections() const { return shared_sections_.load(std::memory_order_relaxed); }

  // f(part) for each part in [0, parts); the exception of the lowest-numbered worker that threw, if any,
  // is rethrown after every worker has finished. Not reentrant: f must not call run() on this team.
  template <class F>
  void run(int parts, F&& f) {
    using Fn = std::remove_reference_t<F>;
    run_erased(
        parts, [](void* ctx, int part) { (*static_cast<Fn*>(ctx))(part); },
        const_cast<void*>(static_cast<const void*>(&f)));
  }

 private:
  using Body = void (*)(void*, int);
  void run_erased(int parts, Body body, void* ctx);
  void worker_loop(int w);
  void run_parts(int w, int n);

  std::vector<std::thread> workers_;
  std::atomic<int> active_{1};
  std::atomic<long long> shared_sections_{0};
  // The section being run: written by the caller before epoch_ moves, read by workers after.
  Body body_ = nullptr;
  void* ctx_ = nullptr;
  int parts_ = 0;
  std::vector<std::exception_ptr> errors_;
  std::atomic<std::uint64_t> epoch_{0};
  std::atomic<int> finished_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::condition_variable cv_;
};

// The team of the sections run on this thread; nullptr when none (then everything runs on the caller).
ThreadTeam* active_team();

// Makes `team` this thread's active team for the scope's lifetime (nullptr: none), restoring the previous.
class TeamScope {
 public:
  explicit TeamScope(ThreadTeam* team);
  ~TeamScope();
  TeamScope(const TeamScope&) = delete;
  TeamScope& operator=(const TeamScope&) = delete;

 private:
  ThreadTeam* previous_;
};

// f(part) for every part in [0, parts): on `team` when there is one with more than one active worker and
// more than one part, on the caller otherwise.
template <class F>
void team_run(ThreadTeam* team, int parts, F&& f) {
  if (team && team->active() > 1 && parts > 1) {
    team->run(parts, f);
    return;
  }
  for (int p = 0; p < parts; ++p) f(p);
}

}  // namespace tdgr
