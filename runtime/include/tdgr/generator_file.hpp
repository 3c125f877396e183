#pragma once
// An exported generator (schema/generator.fbs, identifier TDGG), verified from a caller-owned buffer:
// the FlatBuffers Verifier, the identifier, the schema version, every tensor's shape, finite weights,
// one trajectory length per task; every tensor's name and shape against the layout its UnetConfig
// (tdgr/unet_layout.hpp) or GanConfig describes. The runtime does not sample from it; verification is here
// so that any consumer (tdgr-run inspect, a sampler on another machine) gets the same checks. Never throws.
#include <cstddef>
#include <cstdint>

#include "tdgr/checksum.hpp"
#include "tdgr/status.hpp"

namespace tdgr {

namespace fb {
struct Generator;
}

// schema/generator.fbs: 1 for diffusion generators, 2 for the WGAN-GP one; both load.
constexpr std::uint32_t kGeneratorSchemaVersion = 1;
constexpr std::uint32_t kGanGeneratorSchemaVersion = 2;

struct GeneratorInfo {
  const fb::Generator* root = nullptr;
  long long num_params = 0;
  std::size_t weight_bytes = 0;
  int num_tensors = 0;
  int num_tasks = 0;
  ChecksumCheck checksum;  // verified, or absent in a file written before checksums
};

Status load_generator(const void* data, std::size_t size, GeneratorInfo* out);

}  // namespace tdgr
