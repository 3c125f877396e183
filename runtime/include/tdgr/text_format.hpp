#pragma once
// printf-style formatting into a caller's fixed buffer, for the core's status messages and tensor names,
// written here so that the core calls no C library printf on any target: newlib's (bare metal) reaches
// malloc through its number conversion, and a status message must never touch the heap.
//
// The conversions the project's messages use: %s (with a precision, "%.*s"), %c, %%, %d %i %u %x %X with
// the length modifiers l, ll and z, the flags '0' and '-' and a field width ("%08x"), and %g (precision
// up to 15, default 6, printed as C prints it; the last digit may differ from C's in rare ties).
// Anything else is copied as it stands. The output is always terminated and truncated to fit; returns
// the length written.
#include <cstdarg>
#include <cstddef>

namespace tdgr {

std::size_t format_text(char* out, std::size_t capacity, const char* fmt, ...)
    __attribute__((format(printf, 3, 4)));
std::size_t format_text_v(char* out, std::size_t capacity, const char* fmt, std::va_list args);

}  // namespace tdgr
