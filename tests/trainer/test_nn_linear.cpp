// Gradient checks of Linear, ReLU and the MSE loss; Adam against a hand-computed step.
#include "trainer/gradcheck.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/linear.hpp"
#include "trainer/nn/losses.hpp"

using namespace tdgr;
using test::MatD;

TEST_CASE("gradcheck: Linear") {
  Rng rng(1);
  nn::Linear<double> fc(7, 5, "fc");
  fc.init(rng);
  MatD x = test::random_matrix(4, 7, rng);
  const MatD r = test::random_matrix(4, 5, rng);
  auto loss = [&] {
    MatD y;
    fc.forward(x, y);
    return (y.array() * r.array()).sum();
  };
  MatD y, dx;
  fc.forward(x, y);
  nn::zero_grads(fc.params());
  fc.backward(x, r, &dx);
  test::check_gradient("Linear dx", x, dx, loss);
  const MatD dw = fc.weight.grad, db = fc.bias.grad;
  test::check_gradient("Linear dW", fc.weight.value, dw, loss);
  test::check_gradient("Linear db", fc.bias.value, db, loss);
}

TEST_CASE("gradcheck: ReLU") {
  Rng rng(2);
  MatD x = test::random_matrix(6, 9, rng);
  for (Eigen::Index i = 0; i < x.size(); ++i)  // keep clear of the kink at 0
    if (std::fabs(x.data()[i]) < 0.05) x.data()[i] = 0.3;
  const MatD r = test::random_matrix(6, 9, rng);
  nn::ReLU relu;
  auto loss = [&] {
    MatD y;
    relu.forward(x, y);
    return (y.array() * r.array()).sum();
  };
  MatD y, dx;
  relu.forward(x, y);
  relu.backward(x, y, r, dx);
  test::check_gradient("ReLU dx", x, dx, loss);
}

TEST_CASE("gradcheck: MSE loss") {
  Rng rng(3);
  MatD pred = test::random_matrix(5, 4, rng);
  const MatD target = test::random_matrix(5, 4, rng);
  MatD dpred;
  nn::mse_loss(pred, target, &dpred);
  test::check_gradient("MSE dpred", pred, dpred, [&] { return nn::mse_loss<double>(pred, target, nullptr); });
}

TEST_CASE("Adam: the first two steps match the bias-corrected update") {
  nn::Param<double> p;
  p.resize(1, 2);
  p.value << 1.0, -2.0;
  nn::Adam<double> adam({&p}, nn::AdamConfig{0.1, 0.9, 0.999, 1e-8});
  p.grad << 0.5, -3.0;
  adam.step();
  // step 1: m = 0.1 g, v = 0.001 g^2 -> update = lr * g / (|g| + eps') = lr * sign(g)
  CHECK(p.value(0, 0) == doctest::Approx(0.9).epsilon(1e-7));
  CHECK(p.value(0, 1) == doctest::Approx(-1.9).epsilon(1e-7));
  const double p1 = p.value(0, 0);
  p.grad << 0.5, 1.0;
  adam.step();
  const double m0 = 0.9 * 0.05 + 0.1 * 0.5, v0 = 0.999 * 0.00025 + 0.001 * 0.25;
  const double expect0 = p1 - (0.1 / (1 - 0.81)) * m0 / (std::sqrt(v0) / std::sqrt(1 - 0.999 * 0.999) + 1e-8);
  CHECK(p.value(0, 0) == doctest::Approx(expect0).epsilon(1e-12));
}
