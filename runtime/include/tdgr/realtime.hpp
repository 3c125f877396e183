#pragma once
// Start-up for a control loop that must not jitter (hosted Linux; elsewhere every step reports itself
// unsupported). Called once, on the loop's thread, after every reservation and before the first step:
//  - pin the thread to one CPU, so the scheduler never migrates it (a migration costs the caches);
//  - lock memory: mlockall(MCL_CURRENT | MCL_FUTURE), so no page of the process is paged out or
//    faulted in later; where that is refused (no CAP_IPC_LOCK and RLIMIT_MEMLOCK too small), the
//    regions the loop touches (prefault_and_lock) are locked one by one instead;
//  - pre-fault the stack (touch its next pages), so the loop's deepest call does not fault;
//  - a timer slack of 1 ns, so the loop's sleeps end at their tick rather than up to 50 us later;
//  - optionally SCHED_FIFO at a priority, when the process may (CAP_SYS_NICE or RLIMIT_RTPRIO).
// Each step says whether it took effect and, if not, why (the errno text): the loop still runs, and
// the report tells the user what the latency table was measured under.
#include <cstddef>
#include <string>
#include <vector>

namespace tdgr {

struct RealtimeRequest {
  int cpu = -1;  // -1: the last CPU the process may run on
  bool lock_memory = true;
  std::size_t stack_prefault_bytes = 256 * 1024;  // within the main thread's default 8 MiB
  int fifo_priority = 0;                          // 1..99: SCHED_FIFO at it; 0: the normal scheduler
};

struct RealtimeStep {
  bool done = false;
  std::string detail;  // what was done ("CPU 1"), or why not ("sched_setaffinity: Operation not permitted")
};

struct RealtimeSetup {
  RealtimeStep pin, lock, stack, slack, fifo;
  bool locked_all = false;  // mlockall took; otherwise prefault_and_lock locks region by region
};

RealtimeSetup prepare_realtime(const RealtimeRequest& request);

// Touches every page of [p, p + bytes) (reads and writes back each page's first byte, so the contents
// stay; the memory must be writable) and, unless the whole process is already locked, mlocks it.
// Returns "" or the errno text.
std::string prefault_and_lock(void* p, std::size_t bytes, bool already_locked);

// One line per step, for a report: "  pinned: CPU 1", "  SCHED_FIFO: not requested", ...
std::vector<std::string> describe(const RealtimeSetup& setup);

// The machine's own jitter at a duration: a fixed register-only computation of about `duration_us`,
// timed `calls` times on this thread. Its p99 / p50 is what the platform (interrupts, the hypervisor,
// frequency changes) does to any work of that length, the floor under a loop's ratio.
struct JitterProbe {
  double p50_us = 0, p99_us = 0, max_us = 0;
};
JitterProbe probe_platform_jitter(double duration_us, int calls);

}  // namespace tdgr
