#include "runtime/mlp.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace tdgr {

std::size_t MlpView::scratch_floats() const {
  int widest = 0;
  for (int i = 0; i + 1 < num_layers; ++i) widest = std::max(widest, layers[i].out);
  return 2 * static_cast<std::size_t>(widest);
}

void mlp_forward(const MlpView& view, const float* input, float* output, float* scratch) {
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Vector = Eigen::Map<Eigen::VectorXf>;
  using ConstVector = Eigen::Map<const Eigen::VectorXf>;
  const std::size_t half = view.scratch_floats() / 2;
  const float* x = input;
  for (int i = 0; i < view.num_layers; ++i) {
    const DenseLayerView& l = view.layers[i];
    float* y = (i + 1 == view.num_layers) ? output : scratch + (i % 2) * half;
    Vector out(y, l.out);
    // Unaligned map for the matrix: a model file guarantees only 4-byte alignment of its floats.
    Eigen::Map<const RowMajor> w(l.weight, l.out, l.in);
    out.noalias() = w * ConstVector(x, l.in);
    out += ConstVector(l.bias, l.out);
    switch (l.activation) {
      case Activation::relu:
        out = out.cwiseMax(0.0f);
        break;
      case Activation::tanh:
        out = out.array().tanh();
        break;
      case Activation::none:
        break;
    }
    x = y;
  }
}

}  // namespace tdgr
