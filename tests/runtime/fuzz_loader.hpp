#pragma once
// One input of the model-loader fuzzer (tests/runtime/fuzz_loader.cpp) and of the CI test that replays
// its corpus (tests/runtime/test_fuzz_corpus.cpp): the bytes as a policy and as a generator, in an
// 8-byte aligned copy; whatever verifies is run once, so that any view escaping the buffer is caught.
#include <cstdint>
#include <cstring>
#include <vector>

#include "tdgr/generator_file.hpp"
#include "tdgr/mlp.hpp"
#include "tdgr/policy_model.hpp"

namespace tdgr::test {

struct FuzzOutcome {
  bool policy_ok = false, generator_ok = false;
};

inline FuzzOutcome fuzz_one(const std::uint8_t* data, std::size_t size) {
  FuzzOutcome r;
  std::vector<std::uint64_t> words(size / 8 + 1);
  if (size) std::memcpy(words.data(), data, size);
  PolicyModel m;
  r.policy_ok = load_policy(words.data(), size, &m).ok();
  if (r.policy_ok) {
    std::vector<float> in(static_cast<std::size_t>(m.input_dim()), 0.5f);
    std::vector<float> out(static_cast<std::size_t>(m.action_dim));
    std::vector<float> scratch(m.mlp.scratch_floats());
    mlp_forward(m.mlp, in.data(), out.data(), scratch.data());
  }
  GeneratorInfo g;
  r.generator_ok = load_generator(words.data(), size, &g).ok();
  return r;
}

}  // namespace tdgr::test
