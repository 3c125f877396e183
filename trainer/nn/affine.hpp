#pragma once
// The affine parameters of a normalisation layer (GroupNorm, LayerNorm, BatchNorm1d), as PyTorch holds
// them: "<name>.weight" and "<name>.bias", each 1 x features, reset to ones and zeros (deterministic:
// PyTorch draws nothing for them).
#include <string>

#include "trainer/nn/param.hpp"

namespace tdgr::nn {

template <class T>
void reset_affine(Param<T>& weight, Param<T>& bias) {
  weight.value.setOnes();
  bias.value.setZero();
  weight.grad.setZero();
  bias.grad.setZero();
}

template <class T>
void make_affine(Param<T>& weight, Param<T>& bias, int features, const std::string& name) {
  weight.name = name + ".weight";
  bias.name = name + ".bias";
  weight.resize(1, features);
  bias.resize(1, features);
  reset_affine(weight, bias);
}

}  // namespace tdgr::nn
