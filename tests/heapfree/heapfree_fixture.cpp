// The core fixture's files (tests/core/fixtures) linked into the heap-free harness as read-only data, so
// that it needs no file system (a file's FILE buffer would come from the heap). The assembler includes
// the bytes (.incbin); the build passes their paths and rebuilds this file when they change.
#include "heapfree/heapfree_fixture.hpp"

#include <cstdint>

#if !defined(TDGR_FIXTURE_POLICY) || !defined(TDGR_FIXTURE_CASES)
#error "the build defines TDGR_FIXTURE_POLICY and TDGR_FIXTURE_CASES (paths of the fixture files)"
#endif

asm(".pushsection .rodata\n"
    ".balign 64\n"
    "tdgr_heapfree_policy_begin:\n"
    ".incbin \"" TDGR_FIXTURE_POLICY
    "\"\n"
    "tdgr_heapfree_policy_end:\n"
    ".balign 64\n"
    "tdgr_heapfree_cases_begin:\n"
    ".incbin \"" TDGR_FIXTURE_CASES
    "\"\n"
    "tdgr_heapfree_cases_end:\n"
    ".popsection\n"
    // The table of addresses needs load-time relocations in a position-independent program.
    ".pushsection .data.rel.ro,\"aw\"\n"
    ".balign 8\n"
    ".globl tdgr_heapfree_fixture_table\n"
    "tdgr_heapfree_fixture_table:\n"
#if UINTPTR_MAX == 0xFFFFFFFFu
    ".long tdgr_heapfree_policy_begin, tdgr_heapfree_policy_end\n"
    ".long tdgr_heapfree_cases_begin, tdgr_heapfree_cases_end\n"
#else
    ".quad tdgr_heapfree_policy_begin, tdgr_heapfree_policy_end\n"
    ".quad tdgr_heapfree_cases_begin, tdgr_heapfree_cases_end\n"
#endif
    ".popsection\n");

extern "C" const unsigned char* const tdgr_heapfree_fixture_table[4];

namespace tdgr::heapfree {

namespace {
Blob blob(int i) {
  const auto begin = reinterpret_cast<std::uintptr_t>(tdgr_heapfree_fixture_table[i]);
  const auto end = reinterpret_cast<std::uintptr_t>(tdgr_heapfree_fixture_table[i + 1]);
  return {tdgr_heapfree_fixture_table[i], static_cast<std::size_t>(end - begin)};
}
}  // namespace

Blob fixture_policy() { return blob(0); }
Blob fixture_cases() { return blob(2); }

}  // namespace tdgr::heapfree
