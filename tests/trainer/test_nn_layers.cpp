// Gradient checks (double precision, loss = sum(y .* R)) of the sequence and normalisation layers, the
// extra activations and the L1 loss; golden forwards against hand-computed numbers; PyTorch's length
// arithmetic for (transposed) convolutions.
#include <cmath>
#include <string>
#include <vector>

#include "oracle/concat.hpp"
#include "oracle/conv1d.hpp"
#include "oracle/conv_transpose1d.hpp"
#include "oracle/group_norm.hpp"
#include "oracle/layer_norm.hpp"
#include "trainer/gradcheck.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/batch_norm1d.hpp"
#include "trainer/nn/embedding.hpp"
#include "trainer/nn/losses.hpp"

using namespace tdgr;
using test::MatD;

namespace {

// Checks dx and every parameter gradient of a layer with forward(x, y) / backward(x, dy, dx*) / params().
template <class Layer>
void check_layer(const std::string& what, Layer& layer, MatD x, Rng& rng) {
  MatD y;
  layer.forward(x, y);
  const MatD r = test::random_matrix(y.rows(), y.cols(), rng);
  auto loss = [&] {
    MatD out;
    layer.forward(x, out);
    return (out.array() * r.array()).sum();
  };
  MatD dx;
  nn::zero_grads(layer.params());
  layer.backward(x, r, &dx);
  test::check_gradient(what + " dx", x, dx, loss);
  for (nn::Param<double>* p : layer.params()) {
    const MatD g = p->grad;
    test::check_gradient(what + " " + p->name, p->value, g, loss);
  }
}

// Checks dx of an element-wise activation with forward(x, y) / backward(x, y, dy, dx).
template <class Act>
void check_activation(const std::string& what, const Act& act, MatD x, Rng& rng) {
  const MatD r = test::random_matrix(x.rows(), x.cols(), rng);
  auto loss = [&] {
    MatD y;
    act.forward(x, y);
    return (y.array() * r.array()).sum();
  };
  MatD y, dx;
  act.forward(x, y);
  act.backward(x, y, r, dx);
  test::check_gradient(what + " dx", x, dx, loss);
}

void randomise(nn::Param<double>& p, Rng& rng, double lo, double hi) {
  p.value = test::random_matrix(p.value.rows(), p.value.cols(), rng, lo, hi);
}

MatD row(std::initializer_list<double> v) {
  MatD m(1, static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) m(0, i++) = d;
  return m;
}

void check_close(const MatD& a, const MatD& b, double tol = 1e-12) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  INFO("got " << a << "\nexpected " << b);
  CHECK((a - b).cwiseAbs().maxCoeff() < tol);
}

}  // namespace

// ---------------------------------------------------------------- activations and losses

TEST_CASE("gradcheck: LeakyReLU") {
  Rng rng(11);
  MatD x = test::random_matrix(5, 8, rng);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (std::fabs(x.data()[i]) < 0.05) x.data()[i] = -0.4;
  check_activation("LeakyReLU(0.01)", nn::LeakyReLU{}, x, rng);
  check_activation("LeakyReLU(0.2)", nn::LeakyReLU(0.2), x, rng);
  MatD y;
  nn::LeakyReLU(0.2).forward(row({-2.0, 3.0}), y);
  check_close(y, row({-0.4, 3.0}));
  CHECK(nn::LeakyReLU{}.slope == 0.01);
}

TEST_CASE("gradcheck: Tanh") {
  Rng rng(12);
  check_activation("Tanh", nn::Tanh{}, test::random_matrix(5, 8, rng, -3, 3), rng);
}

TEST_CASE("gradcheck: Mish") {
  Rng rng(13);
  MatD x = test::random_matrix(6, 8, rng, -6, 6);
  x(0, 0) = 25;  // beyond exp's comfortable range of the naive formula in float; still exact here
  x(0, 1) = -25;
  check_activation("Mish", nn::Mish{}, x, rng);
}

TEST_CASE("Mish: golden values and numerical stability") {
  MatD y;
  nn::Mish{}.forward(row({1.0, -1.0, 0.0}), y);
  // mish(1) = tanh(ln(1 + e)), mish(-1) = -tanh(ln(1 + 1/e))
  check_close(y, row({std::tanh(std::log1p(std::exp(1.0))), -std::tanh(std::log1p(std::exp(-1.0))), 0.0}));
  nn::Matrix<float> xf(1, 4), yf, dyf = nn::Matrix<float>::Ones(1, 4), dxf;
  xf << 100.f, -100.f, 1000.f, -1000.f;
  nn::Mish{}.forward(xf, yf);
  nn::Mish{}.backward(xf, yf, dyf, dxf);
  CHECK(yf(0, 0) == 100.f);
  CHECK(yf(0, 2) == 1000.f);
  CHECK(std::isfinite(yf(0, 1)));
  CHECK(std::fabs(yf(0, 3)) < 1e-30f);
  CHECK(dxf.allFinite());
  CHECK(dxf(0, 0) == doctest::Approx(1.0));
  CHECK(std::fabs(dxf(0, 3)) < 1e-30f);
}

TEST_CASE("gradcheck: L1 loss") {
  Rng rng(14);
  MatD pred = test::random_matrix(5, 4, rng);
  MatD target = test::random_matrix(5, 4, rng);
  for (Eigen::Index i = 0; i < pred.size(); ++i)  // away from the kink
    if (std::fabs(pred.data()[i] - target.data()[i]) < 0.05) pred.data()[i] = target.data()[i] + 0.3;
  MatD dpred;
  nn::l1_loss(pred, target, &dpred);
  test::check_gradient("L1 dpred", pred, dpred, [&] { return nn::l1_loss<double>(pred, target, nullptr); });
}

TEST_CASE("L1 loss: mean absolute error, gradient sign / n with 0 at 0") {
  const MatD pred = row({1.0, -2.0, 0.5, 3.0});
  const MatD target = row({0.0, 1.0, 0.5, 1.0});
  MatD d;
  CHECK(nn::l1_loss(pred, target, &d) == doctest::Approx((1 + 3 + 0 + 2) / 4.0));
  check_close(d, row({0.25, -0.25, 0.0, 0.25}));
}

// ---------------------------------------------------------------- convolutions

TEST_CASE("gradcheck: Conv1d") {
  Rng rng(21);
  struct Geometry {
    int in, out, k, s, p, L;
  };
  for (const Geometry& g :
       {Geometry{3, 4, 3, 2, 1, 7}, Geometry{3, 4, 3, 2, 1, 8}, Geometry{2, 3, 5, 1, 2, 6},
        Geometry{4, 2, 1, 1, 0, 5}, Geometry{2, 2, 4, 3, 2, 9}}) {
    nn::Conv1d<double> conv(g.in, g.out, g.k, "conv", g.s, g.p);
    conv.init(rng);
    const std::string what = "Conv1d(" + std::to_string(g.in) + "," + std::to_string(g.out) + ",k" +
                             std::to_string(g.k) + ",s" + std::to_string(g.s) + ",p" + std::to_string(g.p) +
                             ",L" + std::to_string(g.L) + ")";
    check_layer(what, conv, test::random_matrix(3, g.in * g.L, rng), rng);
  }
}

TEST_CASE("gradcheck: ConvTranspose1d") {
  Rng rng(22);
  struct Geometry {
    int in, out, k, s, p, L;
  };
  for (const Geometry& g : {Geometry{3, 2, 4, 2, 1, 5}, Geometry{2, 3, 4, 2, 1, 1},
                            Geometry{2, 2, 3, 1, 1, 4}, Geometry{3, 2, 5, 3, 2, 3}}) {
    nn::ConvTranspose1d<double> conv(g.in, g.out, g.k, "up", g.s, g.p);
    conv.init(rng);
    const std::string what = "ConvTranspose1d(" + std::to_string(g.in) + "," + std::to_string(g.out) + ",k" +
                             std::to_string(g.k) + ",s" + std::to_string(g.s) + ",p" + std::to_string(g.p) +
                             ",L" + std::to_string(g.L) + ")";
    check_layer(what, conv, test::random_matrix(3, g.in * g.L, rng), rng);
  }
}

TEST_CASE("conv length arithmetic matches PyTorch") {
  // Conv1d: L_out = (L + 2p - k) / s + 1 (floor)
  nn::Conv1d<double> same(4, 4, 5, "c", 1, 2), down(4, 4, 3, "d", 2, 1), pointwise(4, 2, 1, "p");
  for (int L : {16, 8, 4, 2}) CHECK(same.out_length(L) == L);
  CHECK(down.out_length(16) == 8);
  CHECK(down.out_length(8) == 4);
  CHECK(down.out_length(4) == 2);
  CHECK(down.out_length(2) == 1);
  CHECK(down.out_length(7) == 4);
  CHECK(down.out_length(1) == 1);
  CHECK(pointwise.out_length(16) == 16);
  nn::Conv1d<double> odd(1, 1, 4, "o", 3, 0);
  CHECK(odd.out_length(10) == 3);  // (10 - 4) / 3 + 1
  // ConvTranspose1d: L_out = (L - 1) s - 2p + k
  nn::ConvTranspose1d<double> up(4, 4, 4, "u", 2, 1);
  CHECK(up.out_length(2) == 4);
  CHECK(up.out_length(4) == 8);
  CHECK(up.out_length(8) == 16);
  CHECK(up.out_length(1) == 2);
  nn::ConvTranspose1d<double> up2(1, 1, 5, "u2", 3, 2);
  CHECK(up2.out_length(4) == 10);  // 3 * 3 - 4 + 5
  // and the forward's output width follows
  Rng rng(23);
  MatD y;
  down.forward(test::random_matrix(2, 4 * 7, rng), y);
  CHECK(y.cols() == 4 * 4);
  up.forward(test::random_matrix(2, 4 * 4, rng), y);
  CHECK(y.cols() == 4 * 8);
  same.forward(test::random_matrix(2, 4 * 16, rng), y);
  CHECK(y.cols() == 4 * 16);
}

TEST_CASE("Conv1d: golden forward") {
  SUBCASE("1 -> 1, kernel 3, stride 2, padding 1") {
    nn::Conv1d<double> conv(1, 1, 3, "c", 2, 1);
    conv.weight.value << 1, 2, 3;
    conv.bias.value << 0.5;
    MatD y;
    conv.forward(row({1, 2, 3, 4, 5}), y);
    // windows over [0 | 1 2 3 4 5 | 0] at -1, 1, 3: 0+2+6, 2+6+12, 4+10+0
    check_close(y, row({8.5, 20.5, 14.5}));
  }
  SUBCASE("2 -> 1, kernel 2: weight (out, in, k) row-major") {
    nn::Conv1d<double> conv(2, 1, 2, "c");
    conv.weight.value << 1, -1, 2, 0.5;  // W[0,0,:] = (1, -1), W[0,1,:] = (2, 0.5)
    MatD y;
    conv.forward(row({1, 2, 3, 10, 20, 30}), y);
    // y[l] = x0[l] - x0[l+1] + 2 x1[l] + 0.5 x1[l+1]
    check_close(y, row({29, 54}));
  }
  SUBCASE("1 -> 2, kernel 1, batch 2: channel-major output rows and per-channel bias") {
    nn::Conv1d<double> conv(1, 2, 1, "c");
    conv.weight.value << 2, -1;
    conv.bias.value << 1, 10;
    MatD x(2, 3), y;
    x << 1, 2, 3, 4, 5, 6;
    conv.forward(x, y);
    MatD expect(2, 6);
    expect << 3, 5, 7, 9, 8, 7, 9, 11, 13, 6, 5, 4;
    check_close(y, expect);
  }
}

TEST_CASE("ConvTranspose1d: golden forward") {
  SUBCASE("1 -> 1, kernel 4, stride 2, padding 1 doubles the length") {
    nn::ConvTranspose1d<double> up(1, 1, 4, "u", 2, 1);
    up.weight.value << 1, 2, 3, 4;
    up.bias.value << 0;
    MatD y;
    up.forward(row({1, 2, 3}), y);
    // full output (length 8): 1*(1,2,3,4) at 0, 2*(1,2,3,4) at 2, 3*(1,2,3,4) at 4 = 1 2 5 8 9 14 9 12;
    // padding 1 crops one position at each end
    check_close(y, row({2, 5, 8, 9, 14, 9}));
  }
  SUBCASE("2 -> 1, kernel 2: weight (in, out, k)") {
    nn::ConvTranspose1d<double> up(2, 1, 2, "u");
    up.weight.value << 1, 2, 3, 4;  // W[0,0,:] = (1, 2), W[1,0,:] = (3, 4)
    up.bias.value << 0;
    MatD y;
    up.forward(row({1, 1, 2, 0}), y);
    // channel 0: (1,2) at 0 + (1,2) at 1 = 1 3 2; channel 1: 2*(3,4) at 0 = 6 8 0
    check_close(y, row({7, 11, 2}));
  }
  SUBCASE("1 -> 2, kernel 2: stored (in x out*k), bias per output channel") {
    nn::ConvTranspose1d<double> up(1, 2, 2, "u");
    up.weight.value << 1, 2, 3, 4;  // W[0,0,:] = (1, 2), W[0,1,:] = (3, 4)
    up.bias.value << 10, 20;
    MatD y;
    up.forward(row({1}), y);
    check_close(y, row({11, 12, 23, 24}));
  }
}

TEST_CASE("ConvTranspose1d is the adjoint of Conv1d with the same weight") {
  Rng rng(24);
  for (int L : {8, 9}) {  // the downsample conv (3/2/1) against a transposed conv of the same geometry
    nn::Conv1d<double> conv(3, 5, 3, "c", 2, 1);
    nn::ConvTranspose1d<double> convt(5, 3, 3, "t", 2, 1);
    conv.init(rng);
    convt.weight.value = conv.weight.value;  // both (5 x 3*3)
    conv.bias.value.setZero();
    const MatD x = test::random_matrix(2, 3 * L, rng);
    MatD y;
    conv.forward(x, y);
    const MatD u = test::random_matrix(y.rows(), y.cols(), rng);
    MatD v;
    convt.forward(u, v);
    if (v.cols() != x.cols()) continue;  // (L + 2p - k) not divisible by s: lengths differ (L = 8)
    CHECK((y.array() * u.array()).sum() == doctest::Approx((x.array() * v.array()).sum()).epsilon(1e-12));
  }
  nn::Conv1d<double> conv(3, 5, 4, "c", 2, 1);  // 4/2/1: 8 -> 4 -> 8
  nn::ConvTranspose1d<double> convt(5, 3, 4, "t", 2, 1);
  conv.init(rng);
  convt.weight.value = conv.weight.value;
  conv.bias.value.setZero();
  const MatD x = test::random_matrix(2, 3 * 8, rng);
  MatD y, v;
  conv.forward(x, y);
  const MatD u = test::random_matrix(y.rows(), y.cols(), rng);
  convt.forward(u, v);
  REQUIRE(v.cols() == x.cols());
  CHECK((y.array() * u.array()).sum() == doctest::Approx((x.array() * v.array()).sum()).epsilon(1e-12));
}

TEST_CASE("conv init follows PyTorch's fan_in") {
  Rng rng(25);
  nn::Conv1d<double> conv(6, 8, 5, "c");  // fan_in = 30
  conv.init(rng);
  const double b1 = 1 / std::sqrt(30.0);
  CHECK(conv.weight.value.cwiseAbs().maxCoeff() <= b1);
  CHECK(conv.weight.value.cwiseAbs().maxCoeff() > 0.8 * b1);
  CHECK(conv.bias.value.cwiseAbs().maxCoeff() <= b1);
  nn::ConvTranspose1d<double> up(6, 2, 4, "u");  // fan_in = weight.size(1) * k = 2 * 4 = 8
  up.init(rng);
  const double b2 = 1 / std::sqrt(8.0);
  CHECK(up.weight.value.rows() == 6);
  CHECK(up.weight.value.cols() == 8);
  CHECK(up.weight.value.cwiseAbs().maxCoeff() <= b2);
  CHECK(up.weight.value.cwiseAbs().maxCoeff() > 0.8 * b2);
  CHECK(up.bias.value.cwiseAbs().maxCoeff() <= b2);
  CHECK(conv.weight.name == "c.weight");
  CHECK(up.bias.name == "u.bias");
}

// ---------------------------------------------------------------- normalisation

TEST_CASE("gradcheck: GroupNorm") {
  Rng rng(31);
  nn::GroupNorm<double> gn(8, 16, "gn");
  randomise(gn.weight, rng, 0.5, 1.5);
  randomise(gn.bias, rng, -0.5, 0.5);
  check_layer("GroupNorm(8,16) L5", gn, test::random_matrix(3, 16 * 5, rng, -2, 2), rng);
  check_layer("GroupNorm(8,16) L1", gn, test::random_matrix(3, 16, rng, -2, 2), rng);
  nn::GroupNorm<double> gn1(1, 4, "gn1");
  check_layer("GroupNorm(1,4) L3", gn1, test::random_matrix(2, 4 * 3, rng, -2, 2), rng);
}

TEST_CASE("GroupNorm: golden forward") {
  nn::GroupNorm<double> gn(2, 4, "gn");
  gn.weight.value << 1, 2, 1, 1;
  gn.bias.value << 0, 0, 0, 5;
  MatD y;
  // L = 2; group 0 = channels 0, 1 = (1 2 | 3 4): mean 2.5, var 1.25; group 1 = (0 0 | 2 2): mean 1, var 1
  gn.forward(row({1, 2, 3, 4, 0, 0, 2, 2}), y);
  const double r0 = 1 / std::sqrt(1.25 + 1e-5), r1 = 1 / std::sqrt(1 + 1e-5);
  check_close(y, row({-1.5 * r0, -0.5 * r0, 2 * 0.5 * r0, 2 * 1.5 * r0, -r1, -r1, 5 + r1, 5 + r1}));
}

TEST_CASE("gradcheck: LayerNorm") {
  Rng rng(32);
  nn::LayerNorm<double> ln(7, "ln");
  randomise(ln.weight, rng, 0.5, 1.5);
  randomise(ln.bias, rng, -0.5, 0.5);
  check_layer("LayerNorm(7)", ln, test::random_matrix(4, 7, rng, -2, 2), rng);
  MatD y;
  nn::LayerNorm<double> plain(4, "p");
  plain.forward(row({1, 2, 3, 4}), y);
  const double r = 1 / std::sqrt(1.25 + 1e-5);
  check_close(y, row({-1.5 * r, -0.5 * r, 0.5 * r, 1.5 * r}));
}

TEST_CASE("gradcheck: ChannelLayerNorm") {
  Rng rng(33);
  nn::ChannelLayerNorm<double> ln(6, "attn.norm");
  randomise(ln.g, rng, 0.5, 1.5);
  randomise(ln.b, rng, -0.5, 0.5);
  check_layer("ChannelLayerNorm(6) L4", ln, test::random_matrix(3, 6 * 4, rng, -2, 2), rng);
  CHECK(ln.g.name == "attn.norm.g");
  MatD y;
  nn::ChannelLayerNorm<double> plain(2, "p");
  plain.forward(row({1, 5, 3, 5}), y);  // position 0: (1, 3) -> -/+ 1/sqrt(1+eps); position 1: (5, 5) -> 0
  const double r = 1 / std::sqrt(1 + 1e-5);
  check_close(y, row({-r, 0, r, 0}));
}

TEST_CASE("gradcheck: BatchNorm1d") {
  Rng rng(34);
  for (double eps : {1e-5, 0.8}) {
    nn::BatchNorm1d<double> bn(5, "bn", eps);
    randomise(bn.weight, rng, 0.5, 1.5);
    randomise(bn.bias, rng, -0.5, 0.5);
    check_layer("BatchNorm1d train eps " + std::to_string(eps), bn, test::random_matrix(6, 5, rng, -2, 2),
                rng);
    bn.running_mean = test::random_matrix(1, 5, rng, -0.5, 0.5);
    bn.running_var = test::random_matrix(1, 5, rng, 0.5, 2);
    bn.eval();
    check_layer("BatchNorm1d eval eps " + std::to_string(eps), bn, test::random_matrix(6, 5, rng, -2, 2),
                rng);
  }
}

TEST_CASE("BatchNorm1d: batch statistics, running-stat update and eval mode") {
  nn::BatchNorm1d<double> bn(2, "bn");
  CHECK(bn.training());
  MatD x(4, 2), y;
  x << 1, 0, 2, 0, 3, 2, 4, 2;
  bn.forward(x, y);
  // column 0: mean 2.5, biased var 1.25, unbiased 5/3; column 1: mean 1, var 1, unbiased 4/3
  const double r0 = 1 / std::sqrt(1.25 + 1e-5), r1 = 1 / std::sqrt(1 + 1e-5);
  MatD expect(4, 2);
  expect << -1.5 * r0, -r1, -0.5 * r0, -r1, 0.5 * r0, r1, 1.5 * r0, r1;
  check_close(y, expect);
  check_close(bn.running_mean, row({0.25, 0.1}));
  check_close(bn.running_var, row({0.9 + 0.1 * 5 / 3.0, 0.9 + 0.1 * 4 / 3.0}));
  CHECK(bn.num_batches_tracked == 1);
  bn.eval();
  bn.forward(row({1, 1}), y);
  check_close(
      y, row({(1 - 0.25) / std::sqrt(0.9 + 0.5 / 3 + 1e-5), (1 - 0.1) / std::sqrt(0.9 + 0.4 / 3 + 1e-5)}));
  CHECK(bn.num_batches_tracked == 1);
  nn::BatchNorm1d<double> gan(3, "g", 0.8);  // the reference GAN's BatchNorm1d(n, 0.8)
  CHECK(gan.eps() == 0.8);
  CHECK(gan.momentum() == 0.1);
  CHECK(gan.params().size() == 2);
}

// ---------------------------------------------------------------- embedding and concat

TEST_CASE("SinusoidalPosEmb: Diffuser's layout and frequencies") {
  nn::SinusoidalPosEmb emb(8);  // half 4, freq_k = 10000^(-k/3)
  MatD y;
  emb.forward(std::vector<double>{0, 1, 999}, y);
  REQUIRE(y.rows() == 3);
  REQUIRE(y.cols() == 8);
  check_close(y.row(0), row({0, 0, 0, 0, 1, 1, 1, 1}));
  for (int k = 0; k < 4; ++k) {
    const double f = std::pow(10000.0, -k / 3.0);
    CHECK(y(1, k) == doctest::Approx(std::sin(f)).epsilon(1e-12));
    CHECK(y(1, 4 + k) == doctest::Approx(std::cos(f)).epsilon(1e-12));
    CHECK(y(2, k) == doctest::Approx(std::sin(999 * f)).epsilon(1e-10));
    CHECK(y(2, 4 + k) == doctest::Approx(std::cos(999 * f)).epsilon(1e-10));
  }
  nn::Matrix<float> yf;
  Eigen::VectorXf t(2);
  t << 3, 500;
  nn::SinusoidalPosEmb(128).forward(t, yf);
  CHECK(yf.cols() == 128);
  CHECK(yf(1, 63) == doctest::Approx(std::sin(500 * 1e-4)).epsilon(1e-4));  // freq_63 = 1e-4
}

TEST_CASE("gradcheck: concat") {
  Rng rng(41);
  MatD a = test::random_matrix(3, 4, rng), b = test::random_matrix(3, 6, rng);
  const MatD r = test::random_matrix(3, 10, rng);
  auto loss = [&] {
    MatD y;
    nn::concat_cols(a, b, y);
    return (y.array() * r.array()).sum();
  };
  MatD da, db;
  nn::split_cols(r, 4, &da, &db);
  test::check_gradient("concat_cols da", a, da, loss);
  test::check_gradient("concat_cols db", b, db, loss);

  // sequence layout: (C1 = 2, L = 3) ++ (C2 = 1, L = 3)
  MatD s1 = test::random_matrix(2, 2 * 3, rng), s2 = test::random_matrix(2, 1 * 3, rng);
  const MatD rs = test::random_matrix(2, 3 * 3, rng);
  auto loss_s = [&] {
    MatD y;
    nn::concat_channels(s1, s2, 3, y);
    return (y.array() * rs.array()).sum();
  };
  MatD d1, d2;
  nn::split_channels(rs, 2, 3, &d1, &d2);
  test::check_gradient("concat_channels d1", s1, d1, loss_s);
  test::check_gradient("concat_channels d2", s2, d2, loss_s);
  nn::split_channels(rs, 2, 3, &d1, nullptr);
  CHECK(d1.cols() == 6);
}

TEST_CASE("concat_channels: channel c of the second input follows the first's channels") {
  MatD a = row({1, 2, 3, 4}), b = row({5, 6});  // a: C1 = 2, L = 2 -> (1 2 | 3 4); b: C2 = 1 -> (5 6)
  MatD y;
  nn::concat_channels(a, b, 2, y);
  check_close(y, row({1, 2, 3, 4, 5, 6}));
}

// ---------------------------------------------------------------- float32 instantiation

TEST_CASE("float32 layers agree with double") {
  Rng rng(51);
  nn::Conv1d<double> cd(3, 4, 5, "c", 1, 2);
  nn::ConvTranspose1d<double> td(4, 2, 4, "t", 2, 1);
  nn::GroupNorm<double> gd(2, 4, "g");
  cd.init(rng);
  td.init(rng);
  nn::Conv1d<float> cf(3, 4, 5, "c", 1, 2);
  nn::ConvTranspose1d<float> tf(4, 2, 4, "t", 2, 1);
  nn::GroupNorm<float> gf(2, 4, "g");
  cf.weight.value = cd.weight.value.cast<float>();
  cf.bias.value = cd.bias.value.cast<float>();
  tf.weight.value = td.weight.value.cast<float>();
  tf.bias.value = td.bias.value.cast<float>();
  const MatD x = test::random_matrix(2, 3 * 6, rng);
  MatD h1, h2, h3, dd;
  cd.forward(x, h1);
  gd.forward(h1, h2);
  td.forward(h2, h3);
  nn::Matrix<float> xf = x.cast<float>(), f1, f2, f3, df, df2, df1;
  cf.forward(xf, f1);
  gf.forward(f1, f2);
  tf.forward(f2, f3);
  CHECK((f3.cast<double>() - h3).cwiseAbs().maxCoeff() < 1e-4);
  const nn::Matrix<float> ones = nn::Matrix<float>::Ones(f3.rows(), f3.cols());
  tf.backward(f2, ones, &df2);
  gf.backward(f1, df2, &df1);
  cf.backward(xf, df1, &df);
  CHECK(df.rows() == 2);
  CHECK(df.cols() == 18);
  CHECK(df.allFinite());
  nn::LayerNorm<float> lf(18, "l");
  nn::ChannelLayerNorm<float> clf(3, "cl");
  nn::BatchNorm1d<float> bf(18, "b");
  lf.forward(xf, f1);
  lf.backward(xf, f1, &df);
  clf.forward(xf, f1);
  clf.backward(xf, f1, &df);
  bf.forward(xf, f1);
  bf.backward(xf, f1, &df);
  nn::Matrix<float> lo;
  nn::LeakyReLU(0.2).forward(xf, lo);
  nn::Tanh{}.forward(xf, lo);
  CHECK(nn::l1_loss<float>(xf, lo, &df) > 0);
  CHECK(df.allFinite());
}
