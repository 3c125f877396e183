// The core's own printf (tdgr/text_format.hpp), which replaces the C library's so that no target's
// printf (newlib's reaches malloc) is linked: every conversion the core uses against this host's
// snprintf, on every target the core builds for (the cross builds run this under qemu).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tdgr/status.hpp"
#include "tdgr/text_format.hpp"

using namespace tdgr;

namespace {

std::string ours_g(double v) {
  char out[64];
  format_text(out, sizeof out, "%g", v);
  return out;
}
std::string libc_g(double v) {
  char out[64];
  std::snprintf(out, sizeof out, "%g", v);
  return out;
}

}  // namespace

TEST_CASE("integers, strings and padding print as the C library prints them") {
  char ours[128], libc[128];
#define TDGR_SAME(...)                                           \
  do {                                                           \
    format_text(ours, sizeof ours, __VA_ARGS__);                 \
    std::snprintf(libc, sizeof libc, __VA_ARGS__);               \
    CHECK_MESSAGE(std::string(ours) == std::string(libc), libc); \
  } while (0)
  TDGR_SAME("layers[%u].weight: expected %u numbers, found %d", 2u, 262144u, -12);
  TDGR_SAME("%d %d %d %d", 0, -1, 2147483647, -2147483647 - 1);
  TDGR_SAME("%ld %lld %llu", -5L, -9223372036854775807LL - 1, 18446744073709551615ULL);
  TDGR_SAME("%zu bytes, %u", static_cast<std::size_t>(4294967295u), 7u);
  TDGR_SAME("crc32c %08x, computed %08x (MISMATCH)", 0x1a2b3c4du, 0xfu);
  TDGR_SAME("%x %X %8u|%s|%c", 0xdeadbeefu, 0xabcu, 42u, "name", 'c');
  TDGR_SAME("100%% of %s", "it");
  TDGR_SAME("unknown task '%.*s'; valid: %s", 3, "pushed", "push");
  TDGR_SAME("[%-6d|%-3s|%5d|%.2s]", 42, "ab", -7, "xyz");
  TDGR_SAME("%.3g %.1g %.10g %.15g", 3.14159, 0.96, 1.0 / 3.0, 2.0 / 3.0);
#undef TDGR_SAME
}

TEST_CASE("%g gives C's digits for the numbers messages show") {
  const double values[] = {0.0,       -0.0,    1.0,     -1.0,     0.5,        1e6,    999999.0,
                           1234567.0, 0.0001,  0.00001, 1e-5,     3.14159265, 2.3e37, -1e-300,
                           1e300,     0.1,     1e6f,    123456.5, 1e-320,     5e-324, 1.7976931348623157e308,
                           0.02,      65504.0, 1e-7};
  for (double v : values) CHECK_MESSAGE(ours_g(v) == libc_g(v), libc_g(v));
  CHECK(ours_g(1.0 / 0.0) == "inf");
  CHECK(ours_g(-1.0 / 0.0) == "-inf");
  CHECK(ours_g(std::nan("")) == "nan");
  // Random doubles over the whole exponent range: the same text nearly always, and where the last digit
  // differs (a decimal tie the double's binary value just misses), the same number to 6 digits.
  std::uint64_t state = 12345;
  int differ = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    double v;
    const std::uint64_t bits = (state >> 1) & 0x7fefffffffffffffull;  // finite
    std::memcpy(&v, &bits, sizeof v);
    const std::string a = ours_g(v), b = libc_g(v);
    if (a != b) {
      ++differ;
      const double x = std::strtod(a.c_str(), nullptr), y = std::strtod(b.c_str(), nullptr);
      CHECK_MESSAGE(std::abs(x - y) <= 1.5e-5 * std::abs(y), a << " vs " << b);
    }
  }
  CHECK(differ <= n / 1000);
}

TEST_CASE("output is truncated to the buffer and always terminated") {
  char out[8];
  std::memset(out, 'x', sizeof out);
  CHECK(format_text(out, sizeof out, "%s-%d", "abcdef", 12345) == 7);
  CHECK(std::string(out) == "abcdef-");
  char one[1] = {'x'};
  CHECK(format_text(one, 1, "anything") == 0);
  CHECK(one[0] == '\0');
  CHECK(format_text(nullptr, 0, "%d", 5) == 0);
  // A conversion it does not know is copied, never read as an argument.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat"
  CHECK(format_text(out, sizeof out, "%q%") == 3);
#pragma GCC diagnostic pop
  CHECK(std::string(out) == "%q%");
  // Status messages use it: a long one fills the 256-byte buffer and stops.
  const std::string long_name(400, 'a');
  const Status s = Status::error(StatusCode::invalid_model, "%s: too long", long_name.c_str());
  CHECK(std::strlen(s.what()) == sizeof s.message - 1);
}
