#pragma once
// Policy inference: a multilayer perceptron evaluated for one input, on weights used in place from
// wherever they live (a loaded model file, or the trainer's own tensors). This is the one forward
// implementation of the project: the trainer evaluates its learner through it, so what is evaluated is
// what ships. No allocation, no exceptions.
//
// A layer may carry an ownership mask (PackNet, trainer/regularizers/packnet_masks.hpp): the stage that
// owns each weight. A forward for a task then uses only the weights owned by stages up to the task's
// limit, as if the others were zero: the masks ride along with the weights (one byte a weight) instead
// of one copy of the network per task, so that the runtime's memory does not grow with the task count.
#include <cstddef>
#include <cstdint>

namespace tdgr {

enum class Activation { none = 0, relu = 1, tanh = 2 };

constexpr int kMaxMlpLayers = 16;
// An owner mask's value for a weight no stage owns (it is zero and stays out of every forward).
constexpr std::uint8_t kUnownedWeight = 255;
// mlp_forward's owner limit that takes every owned weight (no task-specific masking).
constexpr int kEveryOwner = 254;

struct DenseLayerView {
  int in = 0, out = 0;
  const float* weight = nullptr;  // out x in, row-major; nullptr in an int8 layer
  const float* bias = nullptr;    // out
  Activation activation = Activation::none;
  // out x in, as weight: the stage that owns each weight, or kUnownedWeight; nullptr: no mask.
  const std::uint8_t* owner = nullptr;
  // An int8 layer (schema_version 3): W[r][c] = weight_q[r * in + c] * weight_scale[r], symmetric per
  // output row. Its forward quantises the input too (one symmetric scale for the whole vector, from its
  // largest magnitude), multiplies int8 by int8 into exact int32 sums (AVX-512 VNNI or the Armv8.2 dot
  // product where built for them, else a plain loop: the same integers either way) and scales back in
  // float in one fixed order, so an int8 policy gives the same bits on every target. No owner masks in
  // an int8 layer.
  const std::int8_t* weight_q = nullptr;
  const float* weight_scale = nullptr;
  bool quantized() const { return weight_q != nullptr; }
};

struct MlpView {
  int num_layers = 0;
  DenseLayerView layers[kMaxMlpLayers];

  int input_dim() const { return num_layers ? layers[0].in : 0; }
  int output_dim() const { return num_layers ? layers[num_layers - 1].out : 0; }
  // Floats of scratch that mlp_forward needs: two buffers of the widest hidden layer, and room for the
  // widest int8 layer's quantised input.
  std::size_t scratch_floats() const;
};

// output = MLP(input). `scratch` holds view.scratch_floats() floats; input and output may not alias it.
// In a layer with an owner mask, only the weights with owner <= owner_limit take part (0 .. kEveryOwner);
// masked layers run in the portable kernel's fixed order (mlp.cpp), so trainer and runtime agree bit for
// bit.
void mlp_forward(const MlpView& view, const float* input, float* output, float* scratch,
                 int owner_limit = kEveryOwner);

// Reads one byte of every cache line that mlp_forward reads (weights or int8 weights and scales, owner
// masks, biases), so that a forward soon after finds them in the caches: a realtime loop calls it in its
// wait before a tick, after the other tenants of a shared cache have had 12 ms to evict the weights.
// Returns the bytes read, summed, so the reads cannot be left out.
unsigned mlp_touch(const MlpView& view);

}  // namespace tdgr
