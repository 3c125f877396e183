#pragma once
// One writer per run directory: an advisory lock (flock) on RUN_DIR/.lock, held for the life of the run.
// A second `tdgr train` on the same folder is refused with one line naming the holder's pid; the kernel
// drops the lock when its process dies, so a killed run's lock never blocks the next one. Two runs with
// the same --out used to both finish "complete" with one metrics.json and an interleaved progress.jsonl.
#include <string>

namespace tdgr {

class RunLock {
 public:
  RunLock() = default;
  // Creates dir if needed and takes its lock; throws std::runtime_error("DIR: another tdgr (pid N) is
  // writing this run ...") when it is held.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// Removes the temporaries of killed writers (write_file_atomic's NAME.tmp.PID) in dir and its
// checkpoints/; call it with the run's lock held. Returns how many it removed.
int remove_stale_temporaries(const std::string& dir);

}  // namespace tdgr
