#pragma once
// Policy inference: a multilayer perceptron evaluated for one input, on weights used in place from
// wherever they live (a loaded model file, or the trainer's own tensors). This is the one forward
// implementation of the project: the trainer evaluates its learner through it, so what is evaluated is
// what ships. No allocation, no exceptions.
#include <cstddef>

namespace tdgr {

enum class Activation { none = 0, relu = 1, tanh = 2 };

constexpr int kMaxMlpLayers = 16;

struct DenseLayerView {
  int in = 0, out = 0;
  const float* weight = nullptr;  // out x in, row-major
  const float* bias = nullptr;    // out
  Activation activation = Activation::none;
};

struct MlpView {
  int num_layers = 0;
  DenseLayerView layers[kMaxMlpLayers];

  int input_dim() const { return num_layers ? layers[0].in : 0; }
  int output_dim() const { return num_layers ? layers[num_layers - 1].out : 0; }
  // Floats of scratch that mlp_forward needs: two buffers of the widest hidden layer.
  std::size_t scratch_floats() const;
};

// output = MLP(input). `scratch` holds view.scratch_floats() floats; input and output may not alias it.
void mlp_forward(const MlpView& view, const float* input, float* output, float* scratch);

}  // namespace tdgr
