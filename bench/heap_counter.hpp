#pragma once
// Heap calls, counted through the C allocator (Eigen allocates with malloc, and operator new ends there
// too). Include in exactly one file of a benchmark binary: it replaces malloc, calloc and realloc.
// heap_calls() is a running total; without glibc (no __libc_malloc to forward to) it stays 0 and
// kCountsHeap is false.
#include <atomic>
#include <cstddef>

namespace tdgr::bench {
inline std::atomic<long> g_heap_calls{0};
inline long heap_calls() { return g_heap_calls.load(std::memory_order_relaxed); }
}  // namespace tdgr::bench

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) noexcept {
  tdgr::bench::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) noexcept {
  tdgr::bench::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) noexcept {
  tdgr::bench::g_heap_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
namespace tdgr::bench {
constexpr bool kCountsHeap = true;
}
#else
namespace tdgr::bench {
constexpr bool kCountsHeap = false;
}
#endif
