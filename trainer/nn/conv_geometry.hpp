#pragma once
// What a 1-D convolution and its transpose share, whatever their kernels (the fused U-net layers in
// trainer/diffusion/temporal_unet.hpp and their test oracles in tests/oracle/): the geometry, PyTorch's
// weight layout and names, and its fan-in initialisation.
//   Conv1d:          weight (out, in, k) flattened row-major to out x (in * k);  fan-in in * k.
//   ConvTranspose1d: weight (in, out, k) flattened row-major to in x (out * k);  fan-in out * k (PyTorch
//                    takes it from the weight's dimension 1).
// The bias is 1 x out in both.
#include <stdexcept>
#include <string>

#include "trainer/nn/init.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr::nn {

enum class ConvKind { Forward, Transposed };

class ConvGeometry {
 public:
  ConvGeometry() = default;
  // Throws std::invalid_argument "<Conv1d|ConvTranspose1d> <name>: invalid geometry".
  ConvGeometry(ConvKind kind, int in_ch, int out_ch, int kernel, const std::string& name, int stride,
               int padding)
      : kind_(kind), in_(in_ch), out_(out_ch), k_(kernel), s_(stride), p_(padding) {
    if (in_ch <= 0 || out_ch <= 0 || kernel <= 0 || stride <= 0 || padding < 0)
      throw std::invalid_argument(std::string(kind == ConvKind::Forward ? "Conv1d " : "ConvTranspose1d ") +
                                  name + ": invalid geometry");
  }

  int in_channels() const { return in_; }
  int out_channels() const { return out_; }
  int kernel() const { return k_; }
  int stride() const { return s_; }
  int padding() const { return p_; }
  int fan_in() const { return (kind_ == ConvKind::Forward ? in_ : out_) * k_; }

 protected:
  // Names the layer's weight and bias "<name>.weight", "<name>.bias" and gives them PyTorch's shapes.
  template <class T>
  void shape_params(Param<T>& weight, Param<T>& bias, const std::string& name) const {
    weight.name = name + ".weight";
    bias.name = name + ".bias";
    if (kind_ == ConvKind::Forward)
      weight.resize(out_, in_ * k_);
    else
      weight.resize(in_, out_ * k_);
    bias.resize(1, out_);
  }
  // PyTorch's default: weight and bias ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)), the weight drawn first.
  template <class T>
  void init_params(Param<T>& weight, Param<T>& bias, Rng& rng) const {
    init_fan_in(weight, fan_in(), rng);
    init_fan_in(bias, fan_in(), rng);
  }

  ConvKind kind_ = ConvKind::Forward;
  int in_ = 1, out_ = 1, k_ = 1, s_ = 1, p_ = 0;
};

}  // namespace tdgr::nn
