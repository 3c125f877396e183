// libFuzzer target for the runtime's model loaders (an opt-in build; see scripts/fuzz.sh).
// Its corpus, tests/runtime/fuzz_corpus/, is replayed by the CI test runtime/test_fuzz_corpus.cpp.
#include <cstddef>
#include <cstdint>

#include "runtime/fuzz_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tdgr::test::fuzz_one(data, size);
  return 0;
}
