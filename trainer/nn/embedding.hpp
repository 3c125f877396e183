#pragma once
// Diffuser's SinusoidalPosEmb(dim): timesteps (one real or integer value per sample) -> batch x dim,
//   half = dim / 2,  freq_k = exp(-k * ln(10000) / (half - 1)),  k = 0 .. half-1,
//   row = [sin(t * freq_0) .. sin(t * freq_{half-1}) | cos(t * freq_0) .. cos(t * freq_{half-1})].
// Evaluated in the scalar type T like PyTorch does in float32 (the frequencies as exp of T(k) * -scale,
// the products t * freq in T), so float results follow the reference's rounding.
// There are no parameters and no backward: the inputs are the raw integer timesteps (diffusion step t,
// trajectory start index j), which carry no gradient; gradients stop at the MLP that follows.
#include <cassert>
#include <cmath>
#include <stdexcept>

#include "trainer/nn/tensor.hpp"

namespace tdgr::nn {

class SinusoidalPosEmb {
 public:
  SinusoidalPosEmb() = default;
  explicit SinusoidalPosEmb(int dim) : dim_(dim) {
    if (dim < 4 || dim % 2 != 0) throw std::invalid_argument("SinusoidalPosEmb: dim must be even and >= 4");
  }

  // t: any indexable container of batch values (std::vector, Eigen vector) -> y: batch x dim
  template <class Vec, class T>
  void forward(const Vec& t, Matrix<T>& y) const {
    const Eigen::Index B = static_cast<Eigen::Index>(t.size()), half = dim_ / 2;
    ensure_shape(y, B, dim_);
    const T scale = static_cast<T>(std::log(10000.0) / static_cast<double>(half - 1));
    for (Eigen::Index k = 0; k < half; ++k) {
      const T freq = std::exp(static_cast<T>(k) * -scale);
      for (Eigen::Index b = 0; b < B; ++b) {
        const T arg = static_cast<T>(t[static_cast<size_t>(b)]) * freq;
        y(b, k) = std::sin(arg);
        y(b, half + k) = std::cos(arg);
      }
    }
  }

  int dim() const { return dim_; }

 private:
  int dim_ = 4;
};

}  // namespace tdgr::nn
