#pragma once
// The process's peak resident memory, for the trainer's per-stage figures and tdgr-run's report.
// Linux (/proc); elsewhere 0. Hosted runtime, not core: it reads a file.
namespace tdgr {

// Peak resident set size (VmHWM) in bytes; 0 where /proc/self/status is missing.
long long peak_rss_bytes();
// Restarts the peak, so the next reading is the high-water mark from now on (Linux: clear_refs 5);
// does nothing where that is not possible.
void reset_peak_rss();

}  // namespace tdgr
