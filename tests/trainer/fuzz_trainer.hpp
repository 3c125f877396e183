#pragma once
// One input of the trainer's loader fuzzers (tests/trainer/fuzz_trainer.cpp, an opt-in libFuzzer build:
// scripts/fuzz.sh) and of the CI test that replays their corpora
// (tests/trainer/test_fuzz_trainer_corpus.cpp): the bytes as a dataset, a checkpoint or a run's config.json.
// A refusal is a std::runtime_error with one line; anything else escaping (another exception, a crash, a
// sanitizer report, a hang) is a finding.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "trainer/checkpoint.hpp"
#include "trainer/dataset.hpp"
#include "trainer/json.hpp"
#include "trainer/run_config.hpp"

namespace tdgr::test {

enum class TrainerFile { dataset, checkpoint, config };

// True when the input loaded, false when it was refused with a message.
inline bool fuzz_trainer_file(TrainerFile kind, const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    switch (kind) {
      case TrainerFile::dataset:
        (void)parse_dataset(bytes, "fuzz.tdgrd");
        break;
      case TrainerFile::checkpoint: {
        const CheckpointData c = parse_checkpoint(bytes, "fuzz.tdgrc");
        // What resume does next with its texts.
        (void)config_from_json(json::parse(c.config_json, "fuzz.tdgrc: config_json"));
        break;
      }
      case TrainerFile::config: {
        RunConfig c = config_from_json(json::parse(bytes, "config.json"));
        validate(c);
        (void)json::dump(to_json(c), 2);
        break;
      }
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).empty()) throw std::logic_error("a refusal without a message");
    return false;
  }
  return true;
}

}  // namespace tdgr::test
