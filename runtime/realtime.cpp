#include "tdgr/realtime.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>
#endif

namespace tdgr {

namespace {

std::string errno_text(const char* call, int err) { return std::string(call) + ": " + std::strerror(err); }

#if defined(__linux__)
// Touches `bytes` of fresh stack below the caller's frame, 16 KiB a level. noinline, the volatile array
// and using the result after the call (not a tail call: every level keeps its frame) keep it all.
__attribute__((noinline)) unsigned touch_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char chunk[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) chunk[i] = static_cast<unsigned char>(i);
  const unsigned deeper = bytes > kChunk ? touch_stack(bytes - kChunk) : 0;
  return deeper + chunk[0];
}

RealtimeStep pin_thread(int cpu) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0)
    return {false, errno_text("sched_getaffinity", errno)};
  if (cpu < 0)
    for (int c = CPU_SETSIZE - 1; c >= 0; --c)
      if (CPU_ISSET(c, &allowed)) {
        cpu = c;
        break;
      }
  if (cpu < 0 || cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed))
    return {false, "CPU " + std::to_string(cpu) + " is not one this process may run on"};
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof one, &one);
  if (err != 0) return {false, errno_text("pthread_setaffinity_np", err)};
  return {true, "CPU " + std::to_string(cpu)};
}

RealtimeStep set_fifo(int priority) {
  if (priority <= 0) return {false, "not requested (--fifo PRIORITY)"};
  sched_param p{};
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (err != 0) return {false, errno_text("pthread_setschedparam(SCHED_FIFO)", err)};
  return {true, "priority " + std::to_string(priority)};
}
#endif

}  // namespace

RealtimeSetup prepare_realtime(const RealtimeRequest& r) {
  RealtimeSetup s;
#if defined(__linux__)
  s.pin = pin_thread(r.cpu);
  if (r.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      s.locked_all = true;
      s.lock = {true, "mlockall: every present and future page"};
    } else {
      s.lock = {false, errno_text("mlockall", errno) + " (the loop's regions are locked one by one)"};
    }
  } else {
    s.lock = {false, "not requested"};
  }
  volatile unsigned sink = touch_stack(r.stack_prefault_bytes);
  (void)sink;
  s.stack = {true, std::to_string(r.stack_prefault_bytes / 1024) + " KiB touched"};
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0)
    s.slack = {true, "1 ns"};
  else
    s.slack = {false, errno_text("prctl(PR_SET_TIMERSLACK)", errno)};
  s.fifo = set_fifo(r.fifo_priority);
#else
  (void)r;
  s.pin = s.lock = s.stack = s.slack = s.fifo = {false, "not supported on this system"};
#endif
  return s;
}

std::string prefault_and_lock(void* p, std::size_t bytes, bool already_locked) {
  if (!p || bytes == 0) return "";
  volatile unsigned char* b = static_cast<unsigned char*>(p);
  for (std::size_t i = 0; i < bytes; i += 4096) b[i] = b[i];
  b[bytes - 1] = b[bytes - 1];
#if defined(__linux__)
  if (!already_locked && mlock(p, bytes) != 0) return errno_text("mlock", errno);
#else
  (void)already_locked;
#endif
  return "";
}

std::vector<std::string> describe(const RealtimeSetup& s) {
  auto line = [](const char* what, const RealtimeStep& step) {
    return std::string("  ") + what + ": " + (step.done ? "" : "no, ") + step.detail;
  };
  return {line("pinned", s.pin), line("memory locked", s.lock), line("stack pre-faulted", s.stack),
          line("timer slack", s.slack), line("SCHED_FIFO", s.fifo)};
}

JitterProbe probe_platform_jitter(double duration_us, int calls) {
  using Clock = std::chrono::steady_clock;
  auto run = [](long n) {
    double x = 1.0;
    for (long k = 0; k < n; ++k) x = x * 1.0000001 + 1e-9;  // a dependent chain: no memory, no vectors
    return x;
  };
  // Calibrate the chain's length to the duration (the median of a few tries, so one stall does not set it).
  volatile double sink = 0;
  long n = 1000;
  std::vector<double> tries;
  for (int i = 0; i < 5; ++i) {
    const Clock::time_point a = Clock::now();
    sink = sink + run(n);
    tries.push_back(std::chrono::duration<double, std::micro>(Clock::now() - a).count());
  }
  std::sort(tries.begin(), tries.end());
  if (tries[2] > 0) n = std::max(1L, static_cast<long>(n * duration_us / tries[2]));
  std::vector<double> t(static_cast<std::size_t>(std::max(calls, 1)));
  for (double& us : t) {
    const Clock::time_point a = Clock::now();
    sink = sink + run(n);
    us = std::chrono::duration<double, std::micro>(Clock::now() - a).count();
  }
  std::sort(t.begin(), t.end());
  JitterProbe p;
  p.p50_us = t[t.size() / 2];
  p.p99_us = t[std::min(t.size() - 1, t.size() * 99 / 100)];
  p.max_us = t.back();
  return p;
}

}  // namespace tdgr
