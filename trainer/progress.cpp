#include "trainer/progress.hpp"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include <unistd.h>

namespace tdgr {

ProgressLog::ProgressLog(const std::string& path, bool quiet)
    : quiet_(quiet), tty_(::isatty(2)), start_(std::chrono::steady_clock::now()) {
  file_ = std::fopen(path.c_str(), "ab");
  if (!file_) throw std::runtime_error(path + ": cannot open the progress log for appending");
}

ProgressLog::~ProgressLog() {
  if (file_) std::fclose(file_);
}

double ProgressLog::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLog::record(int stage, const char* phase, json::Value fields) {
  json::Value line;
  line.set("time_s", std::round(elapsed_s() * 1000) / 1000);
  line.set("stage", stage);
  line.set("phase", phase);
  if (fields.is_object())
    for (auto& [k, v] : fields.as_object()) line.set(k, v);
  const std::string text = json::dump(line, 0) + "\n";
  std::fwrite(text.data(), 1, text.size(), file_);
  std::fflush(file_);
}

void ProgressLog::status(const std::string& text) {
  if (quiet_) return;
  const double now = elapsed_s();
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
  } else {
    if (now - last_print_s_ < 5.0) return;
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  last_print_s_ = now;
  std::fflush(stderr);
}

void ProgressLog::note(const std::string& text) {
  if (quiet_) return;
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[16];
  std::strftime(stamp, sizeof stamp, "%H:%M:%S", &local);
  std::fprintf(stderr, "%s[%s] %s\n", tty_ ? "\r\033[K" : "", stamp, text.c_str());
  std::fflush(stderr);
}

void ProgressLog::finish_status() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace tdgr
