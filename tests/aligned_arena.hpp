#pragma once
// A test's arena: at least `bytes` bytes starting on a 64-byte boundary (kArenaAlignment), taken from
// the heap once, before the code under test runs.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tdgr::test {

struct Arena64 {
  std::vector<std::uint64_t> words;
  unsigned char* base = nullptr;
  explicit Arena64(std::size_t bytes) : words(bytes / 8 + 16) {
    base = reinterpret_cast<unsigned char*>(words.data());
    base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
  }
};

}  // namespace tdgr::test
