#pragma once
// The temporal U-net of an exported diffusion generator, described from its layout alone: the geometry
// rules its config must meet and every tensor it holds (name, rows x cols), in the order and under the
// names the trainer writes them (trainer/diffusion/temporal_unet.cpp: the reference's state dict).
// The generator loader checks a file's tensors against it; tests/runtime compare it with the trainer's
// own net for every layout, so the two cannot drift apart. Heap-free and never throws.
#include <cstdint>

#include "tdgr/status.hpp"

namespace tdgr {

// schema/generator.fbs UnetConfig, as plain numbers.
struct UnetShape {
  std::uint32_t horizon = 0;
  std::uint32_t state_channels = 0;
  std::uint32_t cond_channels = 0;
  std::uint32_t dim = 0;
  const std::uint32_t* dim_mults = nullptr;
  std::uint32_t levels = 0;  // dim_mults' length
  bool attention = false;
  bool traj_time = false;
  bool input_skip = false;
};

struct UnetTensor {
  const char* name;  // valid only during the visit
  std::uint32_t rows;
  std::uint32_t cols;
};

// The trainer's rules (TemporalUnetConfig::validate): dim even and >= 4, 1 to 16 levels, every
// dim * mult a positive multiple of 8 (GroupNorm(8)), the horizon a multiple of 2^(levels - 1). Also
// bounds every width so that the tensor sizes fit 32 bits.
Status check_unet_shape(const UnetShape& u);

// Calls visit(tensor, context) for every tensor in order, stopping at (and returning) the first failure.
// The shape must have passed check_unet_shape.
using UnetTensorVisitor = Status (*)(const UnetTensor& tensor, void* context);
Status for_each_unet_tensor(const UnetShape& u, UnetTensorVisitor visit, void* context);

// The layout names the trainer writes (`--unet`; "default" is quarter's name in older files).
bool is_known_unet_layout(const char* name);

}  // namespace tdgr
