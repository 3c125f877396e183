#pragma once
// Weight initialisation with the project's seeded RNG (PyTorch's defaults, so the reference's training
// dynamics carry over): Linear and Conv weights and biases ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
#include <cmath>

#include "tdgr/rng.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr::nn {

template <class T>
inline void init_uniform(Param<T>& p, double bound, Rng& rng) {
  for (Eigen::Index i = 0; i < p.value.size(); ++i)
    p.value.data()[i] = static_cast<T>(rng.uniform(-bound, bound));
  p.grad.setZero();
}

template <class T>
inline void init_fan_in(Param<T>& p, int fan_in, Rng& rng) {
  init_uniform(p, 1.0 / std::sqrt(static_cast<double>(fan_in)), rng);
}

}  // namespace tdgr::nn
