#include "runtime/mlp.hpp"

#include <Eigen/Core>
#include <algorithm>

// The products run on Eigen's matrix-vector kernel, called the way the expression
// `y.noalias() = W * x` calls it for a row-major W and a contiguous x (Eigen 3.4, ProductEvaluators.h
// generic_product_impl<..., GemvProduct> and GeneralProduct.h gemv_dense_selector<OnTheRight, RowMajor,
// true>): y set to zero, then the kernel with alpha 1, or a dot product for a single row. The expression's
// wrapper is left out because it also holds a path that copies a strided x into a temporary, which
// references Eigen's aligned_malloc (never taken for a contiguous x, but referenced all the same), and the
// runtime core must not reference the heap at all (tests/heapfree checks its symbols). Same kernel, same
// arguments: results are bit-identical to the expression (tests/core/test_core_mlp.cpp holds them to it).
static_assert(EIGEN_VERSION_AT_LEAST(3, 4, 0), "mlp.cpp calls Eigen 3.4's internal matrix-vector kernel");

namespace tdgr {

namespace {

using Index = Eigen::Index;
using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vector = Eigen::Map<Eigen::VectorXf>;
using ConstVector = Eigen::Map<const Eigen::VectorXf>;

// y[0, rows) = W x, W rows x cols row-major (4-byte alignment is enough: the kernel loads unaligned).
void matrix_vector(const float* w, const float* x, float* y, Index rows, Index cols) {
  Vector out(y, rows);
  out.setZero();
  if (rows == 1) {
    Eigen::Map<const RowMajor> wm(w, rows, cols);
    out.coeffRef(0) += 1.0f * wm.row(0).conjugate().dot(ConstVector(x, cols).col(0));
    return;
  }
  using LhsMapper = Eigen::internal::const_blas_data_mapper<float, Index, Eigen::RowMajor>;
  using RhsMapper = Eigen::internal::const_blas_data_mapper<float, Index, Eigen::ColMajor>;
  Eigen::internal::general_matrix_vector_product<Index, float, LhsMapper, Eigen::RowMajor, false, float,
                                                 RhsMapper, false>::run(rows, cols, LhsMapper(w, cols),
                                                                        RhsMapper(x, 1), y, 1, 1.0f);
}

}  // namespace

std::size_t MlpView::scratch_floats() const {
  int widest = 0;
  for (int i = 0; i + 1 < num_layers; ++i) widest = std::max(widest, layers[i].out);
  return 2 * static_cast<std::size_t>(widest);
}

void mlp_forward(const MlpView& view, const float* input, float* output, float* scratch) {
  const std::size_t half = view.scratch_floats() / 2;
  const float* x = input;
  for (int i = 0; i < view.num_layers; ++i) {
    const DenseLayerView& l = view.layers[i];
    float* y = (i + 1 == view.num_layers) ? output : scratch + (i % 2) * half;
    Vector out(y, l.out);
    matrix_vector(l.weight, x, y, l.out, l.in);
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
