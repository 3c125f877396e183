// mlp_forward's products (runtime/mlp.cpp) against a reference, bit for bit, on every shape and
// alignment (and on every target: this runs under qemu in the cross builds too). By default the reference
// is the Eigen expression `y.noalias() = W * x`, whose kernel mlp.cpp calls directly; with
// TDGR_PORTABLE_MLP it is a plain loop in the documented fixed order.
#include <doctest/doctest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <vector>

#include "tdgr/mlp.hpp"
#include "tdgr/rng.hpp"

using namespace tdgr;

namespace {

using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

#if defined(TDGR_PORTABLE_MLP)
// The fixed order, one row at a time: 16 lanes, pairwise, then the tail (compiled with -ffp-contract=off).
void reference_product(const float* w, const float* x, float* y, int rows, int cols) {
  const int full = cols / 16 * 16;
  for (int r = 0; r < rows; ++r) {
    const float* wr = w + static_cast<std::size_t>(r) * cols;
    float acc[16] = {};
    for (int i = 0; i < full; ++i) acc[i % 16] = acc[i % 16] + wr[i] * x[i];
    for (int half = 8; half >= 1; half /= 2)
      for (int j = 0; j < half; ++j) acc[j] = acc[j] + acc[j + half];
    float sum = acc[0];
    for (int i = full; i < cols; ++i) sum = sum + wr[i] * x[i];
    y[r] = sum;
  }
}
#else
// The forward as mlp.cpp wrote it before it called the kernel: the expression.
void reference_product(const float* w, const float* x, float* y, int rows, int cols) {
  Eigen::Map<Eigen::VectorXf> out(y, rows);
  out.noalias() = Eigen::Map<const RowMajor>(w, rows, cols) * Eigen::Map<const Eigen::VectorXf>(x, cols);
}
#endif

void reference_forward(const MlpView& view, const float* input, float* output, float* scratch) {
  const std::size_t half = view.scratch_floats() / 2;
  const float* x = input;
  for (int i = 0; i < view.num_layers; ++i) {
    const DenseLayerView& l = view.layers[i];
    float* y = (i + 1 == view.num_layers) ? output : scratch + (i % 2) * half;
    Eigen::Map<Eigen::VectorXf> out(y, l.out);
    reference_product(l.weight, x, y, l.out, l.in);
    out += Eigen::Map<const Eigen::VectorXf>(l.bias, l.out);
    if (l.activation == Activation::relu) out = out.cwiseMax(0.0f);
#if defined(TDGR_PORTABLE_MLP)
    if (l.activation == Activation::tanh)
      for (int k = 0; k < l.out; ++k) y[k] = std::tanh(y[k]);
#else
    if (l.activation == Activation::tanh) out = out.array().tanh();
#endif
    x = y;
  }
}

struct Net {
  std::vector<float> storage;  // weights and biases, starting `shift` floats into the vector
  MlpView view;
};

Net make_net(const std::vector<int>& widths, Activation act, int shift, Rng& rng) {
  Net n;
  std::size_t total = static_cast<std::size_t>(shift);
  for (std::size_t i = 0; i + 1 < widths.size(); ++i)
    total += static_cast<std::size_t>(widths[i]) * widths[i + 1] + widths[i + 1];
  n.storage.resize(total);
  for (float& v : n.storage) v = static_cast<float>(rng.uniform(-0.5, 0.5));
  float* p = n.storage.data() + shift;
  n.view.num_layers = static_cast<int>(widths.size()) - 1;
  for (int i = 0; i < n.view.num_layers; ++i) {
    DenseLayerView& l = n.view.layers[i];
    l.in = widths[i];
    l.out = widths[i + 1];
    l.weight = p;
    p += static_cast<std::size_t>(l.in) * l.out;
    l.bias = p;
    p += l.out;
    l.activation = i + 1 == n.view.num_layers ? Activation::none : act;
  }
  return n;
}

}  // namespace

TEST_CASE("mlp_forward is bit-identical to its reference on every shape and alignment") {
  Rng rng(derive_seed(3, "core/mlp"));
  const std::vector<std::vector<int>> shapes = {
      {1, 1},         {5, 1},     {1, 7},        {49, 512, 4},      {49, 64, 64, 4}, {3, 2, 1},
      {17, 33, 9, 2}, {8, 16, 8}, {100, 3, 100}, {49, 512, 512, 4}, {2, 1, 2, 1, 2}};
  long compared = 0;
  for (const auto& widths : shapes)
    for (Activation act : {Activation::relu, Activation::tanh})
      for (int shift : {0, 1, 3}) {
        CAPTURE(widths.front());
        CAPTURE(widths.size());
        CAPTURE(shift);
        Net n = make_net(widths, act, shift, rng);
        std::vector<float> in(static_cast<std::size_t>(widths.front()) + 1);
        for (float& v : in) v = static_cast<float>(rng.uniform(-2.0, 2.0));
        const float* x = in.data() + (shift & 1);  // 4-byte aligned inputs too
        std::vector<float> scratch(n.view.scratch_floats() + 1), ref_scratch(n.view.scratch_floats() + 1);
        std::vector<float> out(static_cast<std::size_t>(widths.back())), ref(out.size());
        mlp_forward(n.view, x, out.data(), scratch.data());
        reference_forward(n.view, x, ref.data(), ref_scratch.data());
        CHECK(std::memcmp(out.data(), ref.data(), out.size() * sizeof(float)) == 0);
        compared += static_cast<long>(out.size());
      }
  MESSAGE("compared " << compared << " outputs bit for bit");
}
