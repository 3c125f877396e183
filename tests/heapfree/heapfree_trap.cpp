// A program with no heap: every allocation and release function of C and C++ is defined here, and
// traps (one line on stderr naming the function, then abort) once main has armed the check. Before main,
// the C and C++ start-up may ask for memory (libstdc++ reserves its emergency exception pool): malloc
// then returns null, which the start-up accepts, and the request is counted. So nothing in this process
// ever gets heap memory, and any call from the runtime core while armed ends the program.
//
// Covered: malloc, calloc, realloc, reallocarray, free, aligned_alloc, posix_memalign, memalign, valloc,
// pvalloc, and every replaceable operator new and delete (plain, array, nothrow, sized, aligned).
// Only stdio-free code may run while armed: write(2), not printf, which allocates stdout's buffer.
#include "heapfree/heapfree_trap.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

volatile bool g_armed = false;
volatile unsigned long g_refused = 0;

void write_all(const char* s) {
  std::size_t n = 0;
  while (s[n]) ++n;
  while (n > 0) {
    const ssize_t w = ::write(2, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Called by every function below: traps when armed, else counts and tells the caller to fail.
void hit(const char* what) {
  if (g_armed) {
    g_armed = false;
    write_all("heapfree: TRAP: ");
    write_all(what);
    write_all(" called while the heap-free check is armed\n");
    std::abort();
  }
  ++g_refused;
}

[[noreturn]] void fatal_before_main(const char* what) {
  write_all("heapfree: ");
  write_all(what);
  write_all(" called before main; this program has no heap\n");
  std::abort();
}

}  // namespace

namespace tdgr::heapfree {
void arm() { g_armed = true; }
void disarm() { g_armed = false; }
bool armed() { return g_armed; }
unsigned long refused_before_arming() { return g_refused; }
}  // namespace tdgr::heapfree

extern "C" {

void* malloc(std::size_t) noexcept {
  hit("malloc");
  return nullptr;
}
void* calloc(std::size_t, std::size_t) noexcept {
  hit("calloc");
  return nullptr;
}
void* realloc(void*, std::size_t) noexcept {
  hit("realloc");
  return nullptr;
}
void* reallocarray(void*, std::size_t, std::size_t) noexcept {
  hit("reallocarray");
  return nullptr;
}
// Nothing was ever handed out, so a release before arming has nothing to do (the dynamic loader may
// free what its own start-up allocator made).
void free(void*) noexcept {
  if (g_armed) hit("free");
}
void* aligned_alloc(std::size_t, std::size_t) noexcept {
  hit("aligned_alloc");
  return nullptr;
}
int posix_memalign(void** p, std::size_t, std::size_t) noexcept {
  hit("posix_memalign");
  *p = nullptr;
  return ENOMEM;
}
void* memalign(std::size_t, std::size_t) noexcept {
  hit("memalign");
  return nullptr;
}
void* valloc(std::size_t) noexcept {
  hit("valloc");
  return nullptr;
}
void* pvalloc(std::size_t) noexcept {
  hit("pvalloc");
  return nullptr;
}

}  // extern "C"

// A throwing operator new may not return null: before main it stops the program.
void* operator new(std::size_t) {
  hit("operator new");
  fatal_before_main("operator new");
}
void* operator new[](std::size_t) {
  hit("operator new[]");
  fatal_before_main("operator new[]");
}
void* operator new(std::size_t, std::align_val_t) {
  hit("operator new (aligned)");
  fatal_before_main("operator new (aligned)");
}
void* operator new[](std::size_t, std::align_val_t) {
  hit("operator new[] (aligned)");
  fatal_before_main("operator new[] (aligned)");
}
void* operator new(std::size_t, const std::nothrow_t&) noexcept {
  hit("operator new (nothrow)");
  return nullptr;
}
void* operator new[](std::size_t, const std::nothrow_t&) noexcept {
  hit("operator new[] (nothrow)");
  return nullptr;
}
void* operator new(std::size_t, std::align_val_t, const std::nothrow_t&) noexcept {
  hit("operator new (aligned, nothrow)");
  return nullptr;
}
void* operator new[](std::size_t, std::align_val_t, const std::nothrow_t&) noexcept {
  hit("operator new[] (aligned, nothrow)");
  return nullptr;
}

void operator delete(void*) noexcept {
  if (g_armed) hit("operator delete");
}
void operator delete[](void*) noexcept {
  if (g_armed) hit("operator delete[]");
}
void operator delete(void*, std::size_t) noexcept {
  if (g_armed) hit("operator delete (sized)");
}
void operator delete[](void*, std::size_t) noexcept {
  if (g_armed) hit("operator delete[] (sized)");
}
void operator delete(void*, std::align_val_t) noexcept {
  if (g_armed) hit("operator delete (aligned)");
}
void operator delete[](void*, std::align_val_t) noexcept {
  if (g_armed) hit("operator delete[] (aligned)");
}
void operator delete(void*, std::size_t, std::align_val_t) noexcept {
  if (g_armed) hit("operator delete (sized, aligned)");
}
void operator delete[](void*, std::size_t, std::align_val_t) noexcept {
  if (g_armed) hit("operator delete[] (sized, aligned)");
}
void operator delete(void*, const std::nothrow_t&) noexcept {
  if (g_armed) hit("operator delete (nothrow)");
}
void operator delete[](void*, const std::nothrow_t&) noexcept {
  if (g_armed) hit("operator delete[] (nothrow)");
}
void operator delete(void*, std::align_val_t, const std::nothrow_t&) noexcept {
  if (g_armed) hit("operator delete (aligned, nothrow)");
}
void operator delete[](void*, std::align_val_t, const std::nothrow_t&) noexcept {
  if (g_armed) hit("operator delete[] (aligned, nothrow)");
}
