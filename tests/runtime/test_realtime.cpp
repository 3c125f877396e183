// tdgr-run --realtime's start-up: each step takes effect or says why not, the stack and the regions are
// touched, and the platform probe times what it was asked to.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif

#include "tdgr/realtime.hpp"

using namespace tdgr;

namespace {
// The first CPU this process may run on (a CI container's cpuset need not hold CPU 0).
int first_allowed_cpu() {
#if defined(__linux__)
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &allowed)) return c;
#endif
  return 0;
}
}  // namespace

TEST_CASE("realtime: pinned to the CPU asked for, the stack touched, the slack set, FIFO only on request") {
  RealtimeRequest r;
  r.lock_memory = false;  // a test process stays unlocked (mlockall's MCL_FUTURE would outlive the case)
  r.cpu = first_allowed_cpu();
  const RealtimeSetup s = prepare_realtime(r);
#if defined(__linux__)
  CHECK(s.pin.done);
  CHECK(s.pin.detail == "CPU " + std::to_string(r.cpu));
  CHECK(sched_getcpu() == r.cpu);
  CHECK(s.stack.done);
  CHECK(s.slack.done);
  CHECK_FALSE(s.lock.done);
  CHECK(s.lock.detail == "not requested");
  CHECK_FALSE(s.fifo.done);
  CHECK(s.fifo.detail.find("not requested") != std::string::npos);
  const std::vector<std::string> lines = describe(s);
  REQUIRE(lines.size() == 5);
  CHECK(lines[0] == "  pinned: CPU " + std::to_string(r.cpu));
  CHECK(lines[4].rfind("  SCHED_FIFO: no, not requested", 0) == 0);

  // a CPU the process may not use is refused, with the reason
  RealtimeRequest bad;
  bad.lock_memory = false;
  bad.cpu = 1000;
  const RealtimeSetup refused = prepare_realtime(bad);
  CHECK_FALSE(refused.pin.done);
  CHECK(refused.pin.detail.find("CPU 1000") != std::string::npos);
#endif
}

TEST_CASE("realtime: SCHED_FIFO takes effect or names the call that refused it") {
  RealtimeRequest r;
  r.lock_memory = false;
  r.fifo_priority = 1;
  const RealtimeSetup s = prepare_realtime(r);
#if defined(__linux__)
  if (s.fifo.done) {
    CHECK(s.fifo.detail == "priority 1");
    CHECK(sched_getscheduler(0) == SCHED_FIFO);
    sched_param normal{};
    CHECK(sched_setscheduler(0, SCHED_OTHER, &normal) == 0);  // back, for the rest of the process
  } else {
    CHECK(s.fifo.detail.find("pthread_setschedparam(SCHED_FIFO)") == 0);
  }
#endif
}

TEST_CASE("realtime: a region is touched without changing it, and locked") {
  std::vector<unsigned char> region(64 * 1024);
  for (std::size_t i = 0; i < region.size(); ++i) region[i] = static_cast<unsigned char>(i * 7);
  const std::string e = prefault_and_lock(region.data(), region.size(), false);
  // as root or within RLIMIT_MEMLOCK (8 MiB on Debian) the lock takes; otherwise the reason is mlock's
  CHECK((e.empty() || e.rfind("mlock: ", 0) == 0));
  for (std::size_t i = 0; i < region.size(); ++i) REQUIRE(region[i] == static_cast<unsigned char>(i * 7));
  CHECK(prefault_and_lock(nullptr, 100, false).empty());
}

TEST_CASE("realtime: the platform probe times work of the length asked for") {
  const JitterProbe p = probe_platform_jitter(200, 200);
  CHECK(p.p50_us > 50);  // calibrated to about 200 us; a loaded machine stretches it, never shrinks it 4x
  CHECK(p.p50_us < 2000);
  CHECK(p.p99_us >= p.p50_us);
  CHECK(p.max_us >= p.p99_us);
}
