#pragma once
// A run's progress: JSON Lines in RUN_DIR/progress.jsonl (appended and flushed line by line, so a
// killed run keeps what it did) and one updating status line on stderr.
#include <chrono>
#include <cstdio>
#include <string>

#include "trainer/json.hpp"

namespace tdgr {

class ProgressLog {
 public:
  ProgressLog(const std::string& path, bool quiet);
  ~ProgressLog();
  ProgressLog(const ProgressLog&) = delete;
  ProgressLog& operator=(const ProgressLog&) = delete;

  double elapsed_s() const;
  // Adds "time_s", "stage" and "phase" in front of the fields and appends one line.
  void record(int stage, const char* phase, json::Value fields);
  // Rewrites the status line (stderr only when it is a terminal; otherwise one line per call is
  // printed at most every few seconds).
  void status(const std::string& text);
  void finish_status();
  // A line that stays: "[HH:MM:SS] text" on stderr (the status line cleared first), never throttled.
  void note(const std::string& text);

 private:
  std::FILE* file_ = nullptr;
  bool quiet_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  double last_print_s_ = -1e9;
};

// "1h02m", "4m05s", "12s"
std::string format_duration(double seconds);

}  // namespace tdgr
