#pragma once
// The core fixture's bytes, linked into the program (heapfree_fixture.cpp). The policy starts at a
// 64-byte aligned address.
#include <cstddef>

namespace tdgr::heapfree {

struct Blob {
  const unsigned char* data;
  std::size_t size;
};

Blob fixture_policy();
Blob fixture_cases();

}  // namespace tdgr::heapfree
