#pragma once
// Policy files for tests: a learner of a given width exported through the trainer's writer, and an
// 8-byte aligned copy of any bytes (what a file read into a caller's buffer looks like).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "tdgr/policy_model.hpp"
#include "trainer/export.hpp"
#include "trainer/learner.hpp"

namespace tdgr::test {

struct AlignedBytes {
  std::vector<std::uint64_t> words;
  std::size_t size = 0;
  explicit AlignedBytes(const std::string& bytes) : words((bytes.size() + 7) / 8 + 1), size(bytes.size()) {
    std::memcpy(words.data(), bytes.data(), bytes.size());
  }
  const void* data() const { return words.data(); }
  unsigned char* bytes() { return reinterpret_cast<unsigned char*>(words.data()); }
};

inline LearnerConfig learner_config(std::vector<int> hidden) {
  LearnerConfig c;
  c.hidden = std::move(hidden);
  return c;
}

inline PolicyProvenance test_provenance() {
  PolicyProvenance p;
  p.run_dir = "tests";
  p.benchmark = "cw10";
  p.method = "finetune";
  p.preset = "test";
  p.run_seed = 7;
  p.stage = 1;
  p.stage_name = "hammer";
  p.eval_episodes = 3;
  p.eval_max_steps = 200;
  p.trainer_success = {0.5, -1, -1, -1, -1, -1, -1, -1, -1, 1.0};
  return p;
}

inline std::string policy_bytes(const Learner& learner) {
  return policy_file_bytes(learner.view(), test_provenance());
}

// The file of a fresh learner of these widths.
inline std::string fresh_policy_bytes(std::vector<int> hidden, std::uint64_t seed = 1) {
  Learner learner(learner_config(std::move(hidden)), seed);
  return policy_bytes(learner);
}

}  // namespace tdgr::test
