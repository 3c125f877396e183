#pragma once
// y = x W^T + b, W stored row-major as (out x in) so that the runtime can use it in place.
#include <string>

#include "trainer/nn/gemm.hpp"
#include "trainer/nn/init.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr::nn {

template <class T>
class Linear {
 public:
  Linear() = default;
  Linear(int in, int out, const std::string& name) : in_(in), out_(out) {
    weight.name = name + ".weight";
    bias.name = name + ".bias";
    weight.resize(out, in);
    bias.resize(1, out);
  }

  void init(Rng& rng) {
    init_fan_in(weight, in_, rng);
    init_fan_in(bias, in_, rng);
  }

  // x: batch x in  ->  y: batch x out
  void forward(const Matrix<T>& x, Matrix<T>& y) const {
    ensure_shape(y, x.rows(), out_);
    product_into(y, x, weight.value.transpose(), Accumulate::No);
    for (Eigen::Index r = 0; r < y.rows(); ++r) y.row(r) += bias.value.row(0);
  }

  // Accumulates dW, db; writes dx (skipped when dx is null, e.g. for the first layer).
  void backward(const Matrix<T>& x, const Matrix<T>& dy, Matrix<T>* dx) {
    product_into(weight.grad, dy.transpose(), x, Accumulate::Yes);
    // Row by row into the bias gradient: no temporary for the column sums.
    for (Eigen::Index r = 0; r < dy.rows(); ++r) bias.grad.row(0) += dy.row(r);
    if (dx) {
      ensure_shape(*dx, x.rows(), in_);
      product_into(*dx, dy, weight.value, Accumulate::No);
    }
  }

  ParamList<T> params() { return {&weight, &bias}; }
  int in() const { return in_; }
  int out() const { return out_; }

  Param<T> weight, bias;

 private:
  int in_ = 0, out_ = 0;
};

}  // namespace tdgr::nn
