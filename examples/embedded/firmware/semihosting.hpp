#pragma once
// Arm semihosting (the debugger's, or qemu's with -semihosting): text to the host's console and the
// program's end with a status. Two calls, `bkpt 0xab` with the operation in r0 and its argument in r1.
#include <cstdint>

namespace semihosting {

inline int call(int op, const void* arg) {
  register int r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline void write(const char* text) { call(0x04, text); }  // SYS_WRITE0: a terminated string

inline void write_line(const char* text) {
  write(text);
  write("\n");
}

// SYS_EXIT: ADP_Stopped_ApplicationExit (qemu exits 0) or ADP_Stopped_RunTimeErrorUnknown (exits 1).
[[noreturn]] inline void exit(bool ok) {
  call(0x18, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(ok ? 0x20026 : 0x20023)));
  for (;;) {
  }
}

}  // namespace semihosting
