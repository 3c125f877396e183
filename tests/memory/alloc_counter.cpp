#include "memory/alloc_counter.hpp"

#include <mujoco/mujoco.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_new{0}, g_delete{0}, g_mj_malloc{0}, g_mj_free{0}, g_mj_bytes{0};

void* counted_alloc(std::size_t n, std::size_t align) {
  g_new.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align)
                                              : std::malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void counted_free(void* p) {
  if (!p) return;
  g_delete.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}

void* mujoco_malloc(std::size_t n) {
  g_mj_malloc.fetch_add(1, std::memory_order_relaxed);
  g_mj_bytes.fetch_add(static_cast<long>(n), std::memory_order_relaxed);
  // MuJoCo asks for 64-byte alignment of its buffers.
  return std::aligned_alloc(64, (n + 63) / 64 * 64);
}
void mujoco_free(void* p) {
  g_mj_free.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n, 0); }
void* operator new[](std::size_t n) { return counted_alloc(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_alloc(n, 0);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

namespace tdgr::test {

AllocCounts alloc_counts() {
  AllocCounts c;
  c.cpp_new = g_new.load();
  c.cpp_delete = g_delete.load();
  c.mujoco_malloc = g_mj_malloc.load();
  c.mujoco_free = g_mj_free.load();
  c.mujoco_bytes = g_mj_bytes.load();
  return c;
}

void install_mujoco_alloc_counter() {
  mju_user_malloc = mujoco_malloc;
  mju_user_free = mujoco_free;
}

}  // namespace tdgr::test
