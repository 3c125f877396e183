// libFuzzer targets for the trainer's loaders, one executable per file kind (TDGR_FUZZ_KIND), built by
// scripts/fuzz.sh. Their corpora, tests/trainer/fuzz_corpus/KIND/, are replayed by CI.
#include <cstddef>
#include <cstdint>

#include "trainer/fuzz_trainer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tdgr::test::fuzz_trainer_file(tdgr::test::TrainerFile::TDGR_FUZZ_KIND, data, size);
  return 0;
}
