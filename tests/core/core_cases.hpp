#pragma once
// The runtime core's fixture (tests/core/fixtures, written on the host by tdgr_make_core_fixture):
//   policy.tdgrp  a policy written by the trainer's exporter (a 49 -> 64 x 2 -> 4 learner, trained briefly)
//   cases.bin     inputs and the host's outputs for it, little-endian:
//                 "TDGC", u32 version (1), u32 count, u32 obs_dim, u32 action_dim, u32 arena_bytes (the
//                 host's plan_policy_inference), then count records of
//                 {u32 task, float obs[obs_dim], float action[action_dim]}.
// Read in place from any byte buffer, with no allocation (the heap-free harness uses it too).
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace tdgr::test {

struct CoreCases {
  std::uint32_t count = 0, obs_dim = 0, action_dim = 0, arena_bytes = 0;
  const unsigned char* records = nullptr;

  static constexpr std::size_t kHeaderBytes = 24;
  std::size_t record_bytes() const { return 4 + 4 * (static_cast<std::size_t>(obs_dim) + action_dim); }
  const unsigned char* record(std::uint32_t i) const { return records + i * record_bytes(); }
  std::uint32_t task(std::uint32_t i) const {
    std::uint32_t t;
    std::memcpy(&t, record(i), 4);
    return t;
  }
  // Copies (the records are only 4-byte aligned) into out[obs_dim] / out[action_dim].
  void obs(std::uint32_t i, float* out) const { std::memcpy(out, record(i) + 4, 4 * obs_dim); }
  void action(std::uint32_t i, float* out) const {
    std::memcpy(out, record(i) + 4 + 4 * static_cast<std::size_t>(obs_dim), 4 * action_dim);
  }
};

// False if the bytes are not a whole version-1 cases file.
inline bool parse_core_cases(const void* data, std::size_t size, CoreCases* out) {
  const auto* p = static_cast<const unsigned char*>(data);
  if (size < CoreCases::kHeaderBytes || std::memcmp(p, "TDGC", 4) != 0) return false;
  std::uint32_t h[5];
  std::memcpy(h, p + 4, sizeof h);
  if (h[0] != 1 || h[2] == 0 || h[2] > 4096 || h[3] == 0 || h[3] > 64) return false;
  CoreCases c;
  c.count = h[1];
  c.obs_dim = h[2];
  c.action_dim = h[3];
  c.arena_bytes = h[4];
  c.records = p + CoreCases::kHeaderBytes;
  if ((size - CoreCases::kHeaderBytes) != static_cast<std::size_t>(c.count) * c.record_bytes()) return false;
  *out = c;
  return true;
}

}  // namespace tdgr::test
