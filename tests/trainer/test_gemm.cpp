// product_into (trainer/nn/gemm.hpp) is Eigen's product with its packing buffers kept per thread: it
// must give `dst.noalias() (+)= lhs * rhs` bit for bit, for every shape the dispatch can take (the
// coefficient-based product, matrix-vector, the blocked kernel with one and with several blocks),
// every storage order, transposed operands and blocks of larger matrices, in float and double.
#include <doctest/doctest.h>

#include <vector>

#include "tdgr/rng.hpp"
#include "trainer/nn/gemm.hpp"
#include "trainer/nn/tensor.hpp"

using namespace tdgr;

namespace {

template <class M>
M random(Eigen::Index r, Eigen::Index c, Rng& rng) {
  M m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = static_cast<typename M::Scalar>(rng.uniform(-1, 1));
  return m;
}

template <class Scalar>
void check_shapes() {
  using Row = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Col = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
  Rng rng(11);
  // small (coefficient-based), vectors, one block, and depths and widths past Eigen's blocking sizes
  const std::vector<std::vector<Eigen::Index>> shapes = {
      {3, 4, 5},    {1, 40, 30},     {40, 1, 30},          {40, 30, 1},    {17, 33, 9},
      {64, 96, 48}, {300, 200, 500}, {1024, 48, 3 * 1024}, {96, 2000, 700}};
  for (const auto& s : shapes) {
    const Eigen::Index m = s[0], n = s[1], k = s[2];
    CAPTURE(m);
    CAPTURE(n);
    CAPTURE(k);
    const Row a = random<Row>(m, k, rng), b = random<Row>(k, n, rng);
    const Row at = a.transpose(), bt = b.transpose();
    const Col ac = a, bc = b;
    const Row start = random<Row>(m, n, rng);
    for (nn::Accumulate acc : {nn::Accumulate::No, nn::Accumulate::Yes}) {
      const auto expect = [&](const auto& l, const auto& r) {
        Row d = start;
        if (acc == nn::Accumulate::Yes)
          d.noalias() += l * r;
        else
          d.noalias() = l * r;
        return d;
      };
      const auto got = [&](const auto& l, const auto& r) {
        Row d = start;
        nn::product_into(d, l, r, acc);
        return d;
      };
      CHECK(got(a, b) == expect(a, b));
      CHECK(got(at.transpose(), b) == expect(at.transpose(), b));
      CHECK(got(a, bt.transpose()) == expect(a, bt.transpose()));
      CHECK(got(ac, bc) == expect(ac, bc));
      // a column-major result, and blocks of larger matrices on both sides
      Col dc = start, ec = start;
      nn::product_into(dc, a, bc, acc);
      if (acc == nn::Accumulate::Yes)
        ec.noalias() += a * bc;
      else
        ec.noalias() = a * bc;
      CHECK(dc == ec);
      const Row big = random<Row>(m + 3, k + 5, rng);
      Row wide = random<Row>(m + 2, n + 7, rng), wide2 = wide;
      nn::product_into(wide.block(1, 3, m, n), big.block(2, 4, m, k), b, acc);
      if (acc == nn::Accumulate::Yes)
        wide2.block(1, 3, m, n).noalias() += big.block(2, 4, m, k) * b;
      else
        wide2.block(1, 3, m, n).noalias() = big.block(2, 4, m, k) * b;
      CHECK(wide == wide2);
    }
  }
}

}  // namespace

TEST_CASE("gemm: product_into equals Eigen's product bit for bit, in float and double") {
  check_shapes<float>();
  check_shapes<double>();
}

TEST_CASE("gemm: a matrix of the wrong shape is resized as Eigen's assignment would") {
  Rng rng(3);
  const nn::Matrix<float> a = random<nn::Matrix<float>>(30, 40, rng),
                          b = random<nn::Matrix<float>>(40, 50, rng);
  nn::Matrix<float> d;
  nn::product_into(d, a, b, nn::Accumulate::No);
  const nn::Matrix<float> e = a * b;
  CHECK(d == e);
}
