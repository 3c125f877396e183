#include "tdgr/text_format.hpp"

#include <cmath>

namespace tdgr {

namespace {

// Appends to a fixed buffer, always leaving room for the terminator.
struct Sink {
  char* out;
  std::size_t capacity;
  std::size_t length = 0;

  void put(char c) {
    if (length + 1 < capacity) out[length] = c;
    ++length;
  }
  void put(const char* s) {
    while (*s) put(*s++);
  }
  void finish() const {
    if (capacity == 0) return;
    out[length < capacity ? length : capacity - 1] = '\0';
  }
};

// Digits of `value` in `base`, most significant first, padded to `width` with `pad`.
void put_unsigned(Sink& sink, unsigned long long value, unsigned base, bool upper, int width, char pad,
                  bool negative) {
  char digits[24];
  int n = 0;
  const char* set = upper ? "0123456789ABCDEF" : "0123456789abcdef";
  do {
    digits[n++] = set[value % base];
    value /= base;
  } while (value != 0);
  const int total = n + (negative ? 1 : 0);
  if (negative && pad == '0') sink.put('-');
  for (int i = total; i < width; ++i) sink.put(pad);
  if (negative && pad != '0') sink.put('-');
  while (n > 0) sink.put(digits[--n]);
}

// C's %g with `precision` significant digits (1 .. 15; 0 counts as 1): %e's form when the exponent is
// below -4 or at least the precision, else %f's, trailing zeros removed.
void put_general(Sink& sink, double v, int precision) {
  const int P = precision < 1 ? 1 : precision > 15 ? 15 : precision;
  if (std::isnan(v)) return sink.put(std::signbit(v) ? "-nan" : "nan");
  if (std::signbit(v)) {
    sink.put('-');
    v = -v;
  }
  if (std::isinf(v)) return sink.put("inf");
  if (v == 0.0) return sink.put('0');
  // v = m * 10^e with m in [1, 10); P digits of m, rounded.
  long long limit = 1;
  for (int i = 0; i < P; ++i) limit *= 10;
  int e = static_cast<int>(std::floor(std::log10(v)));
  // v * 10^(P - 1 - e) in two factors, each finite for every double (even a subnormal one), rounded to
  // nearest with ties to even: C's rounding of an exact decimal tie.
  auto digits_at = [v, P](int e) {
    const int k = P - 1 - e, half = k / 2;
    return static_cast<long long>(std::nearbyint(v * std::pow(10.0, half) * std::pow(10.0, k - half)));
  };
  long long digits = digits_at(e);
  if (digits >= limit) {  // rounding (or log10's last bit) carried into one more digit
    digits = digits_at(++e);
  } else if (digits < limit / 10) {
    digits = digits_at(--e);
  }
  if (digits >= limit) digits = limit - 1;  // (not reached: the bounds above hold after one step)
  char d[16];
  for (int i = P - 1; i >= 0; --i) {
    d[i] = static_cast<char>('0' + digits % 10);
    digits /= 10;
  }
  int last = P - 1;  // the last significant digit once trailing zeros go
  while (last > 0 && d[last] == '0') --last;
  if (e < -4 || e >= P) {
    sink.put(d[0]);
    if (last > 0) {
      sink.put('.');
      for (int i = 1; i <= last; ++i) sink.put(d[i]);
    }
    sink.put('e');
    sink.put(e < 0 ? '-' : '+');
    put_unsigned(sink, static_cast<unsigned long long>(e < 0 ? -e : e), 10, false, 2, '0', false);
  } else if (e >= 0) {
    for (int i = 0; i <= e; ++i) sink.put(d[i]);
    if (last > e) {
      sink.put('.');
      for (int i = e + 1; i <= last; ++i) sink.put(d[i]);
    }
  } else {
    sink.put("0.");
    for (int i = -1; i > e; --i) sink.put('0');
    for (int i = 0; i <= last; ++i) sink.put(d[i]);
  }
}

}  // namespace

std::size_t format_text_v(char* out, std::size_t capacity, const char* fmt, std::va_list args) {
  Sink sink{out, capacity};
  for (const char* p = fmt; *p; ++p) {
    if (*p != '%') {
      sink.put(*p);
      continue;
    }
    const char* start = p++;
    char pad = ' ';
    bool left = false;
    for (;; ++p) {
      if (*p == '0') {
        pad = '0';
      } else if (*p == '-') {
        left = true;
      } else {
        break;
      }
    }
    if (left) pad = ' ';
    int width = 0;
    while (*p >= '0' && *p <= '9') width = width * 10 + (*p++ - '0');
    int precision = -1;
    if (*p == '.') {
      ++p;
      precision = 0;
      if (*p == '*') {
        precision = va_arg(args, int);
        ++p;
      } else {
        while (*p >= '0' && *p <= '9') precision = precision * 10 + (*p++ - '0');
      }
    }
    int longs = 0;
    bool size = false;
    for (;; ++p) {
      if (*p == 'l') {
        ++longs;
      } else if (*p == 'z') {
        size = true;
      } else {
        break;
      }
    }
    const std::size_t field_start = sink.length;
    switch (*p) {
      case '%':
        sink.put('%');
        break;
      case 'c':
        sink.put(static_cast<char>(va_arg(args, int)));
        break;
      case 's': {
        const char* s = va_arg(args, const char*);
        if (!s) s = "(null)";
        for (int i = 0; s[i] && (precision < 0 || i < precision); ++i) sink.put(s[i]);
        break;
      }
      case 'd':
      case 'i': {
        long long v = size         ? static_cast<long long>(va_arg(args, long))  // ssize_t's width
                      : longs >= 2 ? va_arg(args, long long)
                      : longs == 1 ? va_arg(args, long)
                                   : va_arg(args, int);
        const unsigned long long magnitude =
            v < 0 ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
        put_unsigned(sink, magnitude, 10, false, left ? 0 : width, pad, v < 0);
        break;
      }
      case 'u':
      case 'x':
      case 'X': {
        unsigned long long v = size         ? static_cast<unsigned long long>(va_arg(args, std::size_t))
                               : longs >= 2 ? va_arg(args, unsigned long long)
                               : longs == 1 ? va_arg(args, unsigned long)
                                            : va_arg(args, unsigned);
        put_unsigned(sink, v, *p == 'u' ? 10 : 16, *p == 'X', left ? 0 : width, pad, false);
        break;
      }
      case 'g':
        put_general(sink, va_arg(args, double), precision < 0 ? 6 : precision);
        break;
      default:  // not a conversion this formatter knows: copy it as written
        for (const char* q = start; q <= p && *q; ++q) sink.put(*q);
        if (*p == '\0') --p;
        break;
    }
    if (left)  // '-': the field padded on the right to its width
      for (std::size_t n = sink.length - field_start; n < static_cast<std::size_t>(width); ++n) sink.put(' ');
  }
  sink.finish();
  return sink.length < capacity ? sink.length : (capacity ? capacity - 1 : 0);
}

std::size_t format_text(char* out, std::size_t capacity, const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  const std::size_t n = format_text_v(out, capacity, fmt, args);
  va_end(args);
  return n;
}

}  // namespace tdgr
