#pragma once
// A status value for the runtime API: no exceptions cross it, and a message never touches the heap.
#include <cstdarg>

#include "tdgr/text_format.hpp"

namespace tdgr {

enum class StatusCode { ok = 0, invalid_argument, not_found, io_error, invalid_model, fault };

struct Status {
  StatusCode code = StatusCode::ok;
  char message[256] = {0};

  bool ok() const { return code == StatusCode::ok; }
  explicit operator bool() const { return ok(); }
  const char* what() const { return message; }

  static Status success() { return Status{}; }
  // printf-style message (tdgr/text_format.hpp's conversions), truncated to fit the fixed buffer.
  static Status error(StatusCode code, const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    Status s;
    s.code = code;
    va_list args;
    va_start(args, fmt);
    format_text_v(s.message, sizeof s.message, fmt, args);
    va_end(args);
    return s;
  }
};

}  // namespace tdgr
