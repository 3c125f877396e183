// The temporal U-net denoiser and its linear attention: finite-difference gradient checks in double
// (loss = sum(eps .* R)), the reference's parameter counts and names, shapes, conditioning, seeding and
// clone().
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "oracle/conv1d.hpp"
#include "oracle/conv_transpose1d.hpp"
#include "oracle/group_norm.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/gradcheck.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/linear_attention.hpp"

using namespace tdgr;
using diffusion::TemporalUnet;
using diffusion::TemporalUnetConfig;
using test::MatD;

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Normalisation gains and biases start at 1 and 0, which would hide mistakes in their gradients.
template <class ParamList>
void randomise_norms(const ParamList& params, Rng& rng) {
  for (auto* p : params) {
    const bool gain = ends_with(p->name, ".block.2.weight") || ends_with(p->name, ".norm.g");
    const bool bias = ends_with(p->name, ".block.2.bias") || ends_with(p->name, ".norm.b");
    if (gain) p->value = test::random_matrix(p->value.rows(), p->value.cols(), rng, 0.5, 1.5);
    if (bias) p->value = test::random_matrix(p->value.rows(), p->value.cols(), rng, -0.5, 0.5);
  }
}

struct Batch {
  MatD x, cond;
  std::vector<double> t, traj_t;
  diffusion::DenoiserInput<double> input(bool with_traj = true) const {
    diffusion::DenoiserInput<double> in;
    in.x = &x;
    in.t = &t;
    in.traj_t = with_traj ? &traj_t : nullptr;
    in.cond = cond.cols() > 0 ? &cond : nullptr;
    return in;
  }
};

Batch make_batch(const TemporalUnetConfig& cfg, int B, Rng& rng) {
  Batch b;
  b.x = test::random_matrix(B, cfg.state_channels * cfg.horizon, rng);
  b.cond = MatD::Zero(B, cfg.cond_channels);
  for (int i = 0; i < B; ++i) {
    if (cfg.cond_channels > 0) b.cond(i, i % cfg.cond_channels) = 1;
    b.t.push_back(static_cast<double>((37 + 411 * i) % 1000));
    b.traj_t.push_back(static_cast<double>((5 + 23 * i) % 200));
  }
  return b;
}

TemporalUnetConfig tiny_config() {
  TemporalUnetConfig c;
  c.horizon = 8;
  c.state_channels = 5;
  c.cond_channels = 3;
  c.dim = 8;
  c.dim_mults = {1, 2};
  c.attention = true;
  c.traj_time = true;
  return c;
}

// Every parameter tensor of the whole net, a few elements of each (evenly spread), against a
// fourth-order central difference (h = 1e-5). Returns the worst relative error (test::grad_error) over
// all of them. Fourth order because GroupNorm over a handful of values (2 channels x length 2 in the
// small nets) is curved enough that the plain central difference's O(h^2) truncation error reaches
// ~1e-5 on a few elements.
double check_unet_gradients(const TemporalUnetConfig& cfg, std::uint64_t seed, double tol) {
  Rng rng(seed);
  TemporalUnet<double> net(cfg, seed);
  randomise_norms(net.params(), rng);
  const Batch batch = make_batch(cfg, 3, rng);
  const auto in = batch.input();
  MatD eps;
  net.forward(in, eps);
  const MatD r = test::random_matrix(eps.rows(), eps.cols(), rng);
  auto loss = [&] {
    MatD out;
    net.forward(in, out);
    return (out.array() * r.array()).sum();
  };
  nn::zero_grads(net.params());
  net.forward(in, eps);
  net.backward(r);
  double worst = 0;
  std::string worst_name;
  long checked = 0;
  const double h = 1e-5;
  for (nn::Param<double>* p : net.params()) {
    const Eigen::Index n = p->value.size(), stride = std::max<Eigen::Index>(1, n / 4);
    for (Eigen::Index i = 0; i < n; i += stride) {
      double& v = p->value.data()[i];
      const double old = v;
      auto at = [&](double offset) {
        v = old + offset;
        return loss();
      };
      const double d1 = at(h) - at(-h), d2 = at(2 * h) - at(-2 * h);
      v = old;
      const double numeric = (8 * d1 - d2) / (12 * h);  // fourth-order central difference
      const double err = test::grad_error(p->grad.data()[i], numeric);
      if (err > worst) {
        worst = err;
        worst_name = p->name;
      }
      ++checked;
    }
  }
  MESSAGE("U-net gradcheck: " << checked << " elements of " << net.params().size()
                              << " tensors, worst relative error " << worst << " (" << worst_name << ")");
  CHECK(worst < tol);
  return worst;
}

}  // namespace

// ---------------------------------------------------------------- pieces

TEST_CASE("unet: fast Mish matches nn::Mish and its gradient") {
  MatD x(1, 13);
  x << -100, -30, -20, -5, -1.5, -0.3, 0, 1e-4, 0.7, 3, 19.9, 25, 80;
  MatD y_ref, y, dx_ref, dx;
  const MatD dy = MatD::Constant(1, 13, 1.0);
  nn::Mish().forward(x, y_ref);
  nn::Mish().backward(x, y_ref, dy, dx_ref);
  diffusion::unet_detail::mish_forward(x, y);
  diffusion::unet_detail::mish_backward(x, dy, dx);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    INFO("x = " << x(0, i));
    CHECK(y(0, i) == doctest::Approx(y_ref(0, i)).epsilon(1e-12).scale(1e-300));
    CHECK(dx(0, i) == doctest::Approx(dx_ref(0, i)).epsilon(1e-12).scale(1e-300));
  }
  // Float: finite everywhere, and the large-|x| limits (x and 0).
  const nn::Matrix<float> xf = x.cast<float>(), onesf = nn::Matrix<float>::Ones(1, 13);
  nn::Matrix<float> yf, dxf;
  diffusion::unet_detail::mish_forward(xf, yf);
  diffusion::unet_detail::mish_backward(xf, onesf, dxf);
  CHECK(yf.allFinite());
  CHECK(dxf.allFinite());
  CHECK(yf(0, 12) == 80.0f);
  CHECK(dxf(0, 12) == 1.0f);
  CHECK(std::fabs(yf(0, 0)) < 1e-30f);
  for (Eigen::Index i = 0; i < x.size(); ++i) CHECK(yf(0, i) == doctest::Approx(y_ref(0, i)).epsilon(1e-6));
}

// The U-net's CLB-layout layers against the nn layers (sequence layout), through the layout conversion:
// same outputs and same gradients (parameters and input) for the same weights.
template <class Mine, class Ref>
void compare_layers(const std::string& what, Mine& mine, Ref& ref, int in_ch, int L, Rng& rng) {
  const int B = 3;
  for (size_t i = 0; i < mine.params().size(); ++i) {
    auto* p = ref.params()[i];
    p->value = test::random_matrix(p->value.rows(), p->value.cols(), rng);
    mine.params()[i]->value = p->value;
  }
  const MatD x = test::random_matrix(B, in_ch * L, rng);
  MatD y_ref, X, Y, y;
  ref.forward(x, y_ref);
  nn::detail::seq_to_clb(x, in_ch, X);
  mine.forward(X, B, Y);
  nn::detail::clb_to_seq(Y, B, y);
  INFO(what << " L " << L);
  REQUIRE(y.rows() == y_ref.rows());
  REQUIRE(y.cols() == y_ref.cols());
  CHECK((y - y_ref).cwiseAbs().maxCoeff() < 1e-12);
  const MatD dy = test::random_matrix(y.rows(), y.cols(), rng);
  MatD dx_ref, dY, dX, dx;
  nn::zero_grads(ref.params());
  nn::zero_grads(mine.params());
  ref.backward(x, dy, &dx_ref);
  nn::detail::seq_to_clb(dy, Y.rows(), dY);
  mine.backward(X, dY, &dX);
  nn::detail::clb_to_seq(dX, B, dx);
  CHECK((dx - dx_ref).cwiseAbs().maxCoeff() < 1e-12);
  for (size_t i = 0; i < mine.params().size(); ++i) {
    CHECK(mine.params()[i]->name == ref.params()[i]->name);
    CHECK((mine.params()[i]->grad - ref.params()[i]->grad).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("unet: CLB layers match nn::Conv1d, nn::ConvTranspose1d, nn::GroupNorm") {
  Rng rng(3);
  struct Geometry {
    int k, s, p;
  };
  for (const Geometry g : {Geometry{5, 1, 2}, Geometry{3, 2, 1}, Geometry{1, 1, 0}, Geometry{5, 3, 4}})
    for (int L : {1, 2, 3, 4, 7, 16}) {
      if (L + 2 * g.p < g.k) continue;
      nn::Conv1d<double> ref(4, 3, g.k, "c", g.s, g.p);
      diffusion::unet_detail::Conv1d<double> mine(4, 3, g.k, "c", g.s, g.p);
      compare_layers("Conv1d k" + std::to_string(g.k) + " s" + std::to_string(g.s), mine, ref, 4, L, rng);
    }
  for (const Geometry g : {Geometry{4, 2, 1}, Geometry{3, 1, 1}, Geometry{2, 3, 0}})
    for (int L : {1, 2, 4, 5}) {
      nn::ConvTranspose1d<double> ref(4, 3, g.k, "t", g.s, g.p);
      diffusion::unet_detail::ConvTranspose1d<double> mine(4, 3, g.k, "t", g.s, g.p);
      compare_layers("ConvTranspose1d k" + std::to_string(g.k) + " s" + std::to_string(g.s), mine, ref, 4, L,
                     rng);
    }
  for (int groups : {1, 2, 8})
    for (int L : {1, 2, 5}) {
      nn::GroupNorm<double> ref(groups, 8, "g");
      diffusion::unet_detail::GroupNorm<double> mine(groups, 8, "g");
      compare_layers("GroupNorm " + std::to_string(groups), mine, ref, 8, L, rng);
    }
  // The same initialisation as the nn layers from the same stream.
  Rng r1(9), r2(9);
  nn::Conv1d<double> ref(6, 5, 5, "c", 1, 2);
  diffusion::unet_detail::Conv1d<double> mine(6, 5, 5, "c", 1, 2);
  ref.init(r1);
  mine.init(r2);
  CHECK(ref.weight.value == mine.weight.value);
  CHECK(ref.bias.value == mine.bias.value);
  nn::ConvTranspose1d<double> tref(6, 5, 4, "t", 2, 1);
  diffusion::unet_detail::ConvTranspose1d<double> tmine(6, 5, 4, "t", 2, 1);
  tref.init(r1);
  tmine.init(r2);
  CHECK(tref.weight.value == tmine.weight.value);
}

TEST_CASE("unet: CLB layout conversion is the transpose of the sequence layout") {
  Rng rng(4);
  const MatD x = test::random_matrix(3, 2 * 5, rng);  // batch 3, 2 channels, length 5
  MatD X, back;
  nn::detail::seq_to_clb(x, 2, X);
  REQUIRE(X.rows() == 2);
  REQUIRE(X.cols() == 15);
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 2; ++c)
      for (int l = 0; l < 5; ++l) CHECK(X(c, l * 3 + b) == x(b, c * 5 + l));
  nn::detail::clb_to_seq(X, 3, back);
  CHECK(back == x);
}

TEST_CASE("unet: gradcheck of linear attention") {
  Rng rng(11);
  SUBCASE("Diffuser's 4 heads x 32, 8 channels, length 5, batch 17 (16 SIMD lanes + 1)") {
    nn::LinearAttention<double> attn(8, "attn");
    attn.init(rng);
    randomise_norms(attn.params(), rng);
    const MatD x = test::random_matrix(17, 8 * 5, rng, -2, 2);
    MatD y;
    attn.forward(x, y);
    const MatD r = test::random_matrix(y.rows(), y.cols(), rng);
    MatD xv = x;
    auto loss = [&] {
      MatD out;
      attn.forward(xv, out);
      return (out.array() * r.array()).sum();
    };
    MatD dx;
    nn::zero_grads(attn.params());
    attn.forward(xv, y);
    attn.backward(xv, r, &dx);
    test::check_gradient("attention dx", xv, dx, loss);
    for (nn::Param<double>* p : attn.params()) {
      const MatD g = p->grad;
      test::check_gradient("attention " + p->name, p->value, g, loss);
    }
  }
  SUBCASE("2 heads x 3, length 1 (softmax over one key is 1)") {
    nn::LinearAttention<double> attn(4, "attn", 2, 3);
    attn.init(rng);
    randomise_norms(attn.params(), rng);
    MatD x = test::random_matrix(2, 4, rng);
    MatD y;
    attn.forward(x, y);
    const MatD r = test::random_matrix(y.rows(), y.cols(), rng);
    auto loss = [&] {
      MatD out;
      attn.forward(x, out);
      return (out.array() * r.array()).sum();
    };
    MatD dx;
    nn::zero_grads(attn.params());
    attn.forward(x, y);
    attn.backward(x, r, &dx);
    test::check_gradient("attention dx", x, dx, loss);
    for (nn::Param<double>* p : attn.params()) {
      const MatD g = p->grad;
      test::check_gradient("attention " + p->name, p->value, g, loss);
    }
  }
}

TEST_CASE("unet: linear attention forward against a direct evaluation") {
  Rng rng(5);
  const int C = 6, L = 4, heads = 2, dh = 3;
  nn::LinearAttention<double> attn(C, "a", heads, dh);
  attn.init(rng);
  randomise_norms(attn.params(), rng);
  const MatD x = test::random_matrix(2, C * L, rng);
  MatD y;
  attn.forward(x, y);
  for (int b = 0; b < 2; ++b) {
    MatD xs(C, L), n(C, L);  // channels x length
    for (int c = 0; c < C; ++c)
      for (int l = 0; l < L; ++l) xs(c, l) = x(b, c * L + l);
    for (int l = 0; l < L; ++l) {
      const double mean = xs.col(l).mean();
      const double var = (xs.col(l).array() - mean).square().mean();
      for (int c = 0; c < C; ++c)
        n(c, l) =
            (xs(c, l) - mean) / std::sqrt(var + 1e-5) * attn.norm_g.value(0, c) + attn.norm_b.value(0, c);
    }
    const MatD qkv = attn.to_qkv.value * n;  // (3 * heads * dh) x L
    MatD o(heads * dh, L);
    for (int h = 0; h < heads; ++h) {
      MatD q = qkv.block(h * dh, 0, dh, L) / std::sqrt(double(dh));
      MatD k = qkv.block(heads * dh + h * dh, 0, dh, L);
      const MatD v = qkv.block(2 * heads * dh + h * dh, 0, dh, L);
      for (int d = 0; d < dh; ++d) {
        const double z = k.row(d).array().exp().sum();
        k.row(d) = (k.row(d).array().exp() / z).matrix();
      }
      for (int e = 0; e < dh; ++e)
        for (int l = 0; l < L; ++l) {
          double s = 0;
          for (int d = 0; d < dh; ++d) {
            double ctx = 0;
            for (int m = 0; m < L; ++m) ctx += k(d, m) * v(e, m);
            s += ctx * q(d, l);
          }
          o(h * dh + e, l) = s;
        }
    }
    const MatD out = attn.out_weight.value * o;
    for (int c = 0; c < C; ++c)
      for (int l = 0; l < L; ++l)
        CHECK(y(b, c * L + l) ==
              doctest::Approx(xs(c, l) + out(c, l) + attn.out_bias.value(0, c)).epsilon(1e-12));
  }
}

// ---------------------------------------------------------------- the whole net

TEST_CASE("unet: gradcheck of every parameter tensor (t-DGR, attention, H 8, dim 8, mults 1,2)") {
  check_unet_gradients(tiny_config(), 21, 1e-6);
}

TEST_CASE("unet: gradcheck of every parameter tensor (DGR, no attention, 3 levels, identity skips)") {
  TemporalUnetConfig c = tiny_config();
  c.state_channels = 3;
  c.cond_channels = 2;
  c.dim_mults = {1, 1, 2};
  c.attention = false;
  c.traj_time = false;
  check_unet_gradients(c, 22, 1e-6);
}

TEST_CASE("unet: gradcheck with the input skip into the final conv, and its parameter count") {
  TemporalUnetConfig c = tiny_config();
  c.input_skip = true;
  check_unet_gradients(c, 23, 1e-6);
  TemporalUnet<double> net(c, 1);
  CHECK(net.num_params() == c.parameter_count());
  c.input_skip = false;
  CHECK(net.num_params() == c.parameter_count() + c.in_channels() * c.in_channels());
}

TEST_CASE("unet: parameter counts of the reference's configurations") {
  const TemporalUnetConfig paper = TemporalUnetConfig::paper();
  CHECK(paper.dim == 128);
  CHECK(paper.dim_mults == std::vector<int>{1, 2, 4, 8});
  CHECK(paper.attention);
  CHECK(paper.traj_time);
  CHECK(paper.horizon == 16);
  CHECK(paper.in_channels() == 49);
  CHECK(paper.parameter_count() == 66216241);
  CHECK(paper.with_traj_time(false).parameter_count() == 65093809);
  // The paper's t-DGR net, built (66M floats). DGR's is the same net without the trajectory-time
  // tensors (checked name by name on small nets below), so its count is the rest.
  TemporalUnet<float> net(paper, 1);
  CHECK(net.num_params() == 66216241);
  long long traj = 0;
  for (auto* p : net.params())
    if (p->name.find("traj_time_mlp") != std::string::npos) traj += p->size();
  CHECK(net.num_params() - traj == 65093809);
  // The default: the paper's layout at dim 32.
  const TemporalUnetConfig def = TemporalUnetConfig::quarter_paper();
  CHECK(def.dim == 32);
  CHECK(def.dim_mults == std::vector<int>{1, 2, 4, 8});
  CHECK(def.attention);
  CHECK(def.traj_time);
  CHECK(def.parameter_count() == 4530289);
  CHECK(TemporalUnet<float>(def, 1).num_params() == 4530289);
  // The peer's CPU-sized configuration (torch_unet_peer.py --dim 32 --mults 1,2,4): 1,045,169.
  const TemporalUnetConfig small = TemporalUnetConfig::small();
  CHECK(small.parameter_count() == 1045169);
  CHECK(small.with_traj_time(false).parameter_count() == 1007249);
  CHECK(TemporalUnet<float>(small, 1).num_params() == 1045169);
  // The analytic count follows the built layout, with and without attention and trajectory time.
  for (bool attention : {false, true})
    for (bool traj : {false, true}) {
      TemporalUnetConfig c = tiny_config();
      c.attention = attention;
      c.traj_time = traj;
      c.dim_mults = {1, 2, 2};
      CHECK(TemporalUnet<double>(c, 1).num_params() == c.parameter_count());
    }
}

TEST_CASE("unet: DGR's net is t-DGR's without the trajectory-time tensors") {
  for (bool attention : {false, true}) {
    TemporalUnetConfig c = tiny_config();
    c.attention = attention;
    TemporalUnet<double> tdgr_net(c, 1), dgr_net(c.with_traj_time(false), 1);
    std::vector<const nn::Param<double>*> kept;
    for (auto* p : tdgr_net.params())
      if (p->name.find("traj_time_mlp") == std::string::npos) kept.push_back(p);
    const auto dgr = dgr_net.params();
    REQUIRE(kept.size() == dgr.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      std::string name = kept[i]->name;
      const size_t at = name.find("diffusion_time_mlp");
      if (at != std::string::npos) name.replace(at, std::string("diffusion_time_mlp").size(), "time_mlp");
      CHECK(dgr[i]->name == name);
      CHECK(dgr[i]->value.rows() == kept[i]->value.rows());
      CHECK(dgr[i]->value.cols() == kept[i]->value.cols());
    }
  }
}

TEST_CASE("unet: parameter names follow the reference's state dict") {
  TemporalUnetConfig c = tiny_config();
  TemporalUnet<double> net(c, 1);
  std::vector<std::string> names;
  for (auto* p : net.params()) names.push_back(p->name);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  CHECK(names.front() == "diffusion_time_mlp.1.weight");
  CHECK(names[4] == "traj_time_mlp.1.weight");
  CHECK(names[8] == "downs.0.0.blocks.0.block.0.weight");
  CHECK(names.back() == "final_conv.1.bias");
  const std::set<std::string> all(names.begin(), names.end());
  for (const char* n :
       {"downs.0.0.blocks.1.block.2.weight", "downs.0.0.diffusion_time_mlp.1.bias",
        "downs.0.0.traj_time_mlp.1.weight", "downs.1.0.residual_conv.weight", "downs.0.2.fn.norm.g",
        "downs.0.2.fn.fn.to_qkv.weight", "downs.0.2.fn.fn.to_out.bias", "downs.0.3.conv.weight",
        "mid_block1.blocks.0.block.0.bias", "mid_attn.fn.norm.b", "mid_block2.traj_time_mlp.1.bias",
        "ups.0.0.residual_conv.bias", "ups.0.3.conv.weight", "final_conv.0.block.2.bias"})
    CHECK_MESSAGE(all.count(n) == 1, std::string(n));
  CHECK(all.count("downs.1.3.conv.weight") == 0);           // no downsample on the last level
  CHECK(all.count("downs.0.0.residual_conv.weight") == 0);  // 5 + 3 input channels = dim 8: identity
  CHECK(all.count("downs.1.1.residual_conv.weight") == 0);  // identity skip
  TemporalUnet<double> dgr(c.with_traj_time(false), 1);
  const std::string first = dgr.params().front()->name;
  CHECK(first == "time_mlp.1.weight");
  for (auto* p : dgr.params()) CHECK(p->name.find("traj_time") == std::string::npos);
}

TEST_CASE("unet: shapes, Denoiser interface and input checks") {
  TemporalUnetConfig c = tiny_config();
  TemporalUnet<double> net(c, 3);
  CHECK(net.data_dim() == 5 * 8);
  CHECK(net.cond_dim() == 3);
  CHECK(net.uses_traj_time());
  Rng rng(4);
  const Batch b = make_batch(c, 18, rng);  // 16 SIMD lanes in the attention + a tail of 2
  MatD eps;
  net.forward(b.input(), eps);
  CHECK(eps.rows() == 18);
  CHECK(eps.cols() == 40);
  CHECK(eps.allFinite());
  // A sample alone gives the same eps as inside the batch (nothing mixes across the batch).
  for (int i : {0, 17}) {
    Batch one;
    one.x = b.x.row(i);
    one.cond = b.cond.row(i);
    one.t = {b.t[i]};
    one.traj_t = {b.traj_t[i]};
    MatD eps1;
    net.forward(one.input(), eps1);
    CHECK((eps1 - eps.row(i)).cwiseAbs().maxCoeff() < 1e-12);
  }
  net.forward(b.input(), eps);  // back to the batch of 18

  CHECK_THROWS_AS(net.forward(b.input(false), eps), std::invalid_argument);  // traj_t missing
  Batch bad = b;
  bad.x = MatD::Zero(4, 39);
  CHECK_THROWS_AS(net.forward(bad.input(), eps), std::invalid_argument);
  CHECK_THROWS_AS(net.backward(MatD::Zero(3, 40)), std::invalid_argument);  // the last forward had 18
  TemporalUnetConfig odd = c;
  odd.horizon = 7;
  CHECK_THROWS_AS(TemporalUnet<double>(odd, 1), std::invalid_argument);
  TemporalUnetConfig narrow = c;
  narrow.dim = 12;
  CHECK_THROWS_AS(TemporalUnet<double>(narrow, 1), std::invalid_argument);  // 12 is not a multiple of 8
}

TEST_CASE("unet: eps depends on the trajectory time and the conditioning") {
  Rng rng(6);
  TemporalUnetConfig c = tiny_config();
  TemporalUnet<double> net(c, 7);
  Batch b = make_batch(c, 2, rng);
  MatD base, other;
  net.forward(b.input(), base);

  Batch bt = b;
  bt.traj_t[0] += 17;
  net.forward(bt.input(), other);
  CHECK((other.row(0) - base.row(0)).cwiseAbs().maxCoeff() > 1e-6);
  CHECK((other.row(1) - base.row(1)).cwiseAbs().maxCoeff() == 0.0);

  Batch bc = b;
  bc.cond.row(1).setZero();
  bc.cond(1, 2) = 1;
  net.forward(bc.input(), other);
  CHECK((other.row(1) - base.row(1)).cwiseAbs().maxCoeff() > 1e-6);
  CHECK((other.row(0) - base.row(0)).cwiseAbs().maxCoeff() == 0.0);

  Batch bd = b;
  bd.t[1] = 900;
  net.forward(bd.input(), other);
  CHECK((other.row(1) - base.row(1)).cwiseAbs().maxCoeff() > 1e-6);

  // DGR: no trajectory-time path, so traj_t is ignored (and may be absent).
  TemporalUnet<double> dgr(c.with_traj_time(false), 7);
  CHECK_FALSE(dgr.uses_traj_time());
  dgr.forward(b.input(), base);
  dgr.forward(bt.input(), other);
  CHECK(other == base);
  dgr.forward(b.input(false), other);
  CHECK(other == base);
}

TEST_CASE("unet: initialisation is deterministic by seed and clone() is a deep copy") {
  TemporalUnetConfig c = tiny_config();
  TemporalUnet<double> a(c, 42), b(c, 42), d(c, 43);
  const auto pa = a.params(), pb = b.params(), pd = d.params();
  REQUIRE(pa.size() == pb.size());
  bool all_same = true, any_diff = false;
  for (size_t i = 0; i < pa.size(); ++i) {
    all_same = all_same && pa[i]->value == pb[i]->value;
    any_diff = any_diff || pa[i]->value != pd[i]->value;
  }
  CHECK(all_same);
  CHECK(any_diff);
  // PyTorch's default bounds: a conv weight is U(+-1/sqrt(in * k)); GroupNorm starts at 1 and 0.
  for (auto* p : a.params()) {
    if (p->name == "downs.0.0.blocks.0.block.0.weight") {
      CHECK(p->value.cwiseAbs().maxCoeff() <= 1.0 / std::sqrt(8.0 * 5));
      CHECK(p->value.cwiseAbs().maxCoeff() > 0.8 / std::sqrt(8.0 * 5));
    }
    if (p->name == "downs.0.0.blocks.0.block.2.weight") CHECK(p->value == MatD::Ones(1, 8));
    if (p->name == "ups.0.3.conv.weight") CHECK(p->value.cwiseAbs().maxCoeff() <= 1.0 / std::sqrt(8.0 * 4));
  }

  Rng rng(8);
  const Batch batch = make_batch(c, 3, rng);
  MatD ya, yc, yc2;
  a.forward(batch.input(), ya);
  std::unique_ptr<diffusion::Denoiser<double>> copy = a.clone();
  copy->forward(batch.input(), yc);
  CHECK(yc == ya);
  for (auto* p : a.params()) p->value.array() += 0.01;  // the copy does not share weights
  copy->forward(batch.input(), yc2);
  CHECK(yc2 == yc);
  a.forward(batch.input(), ya);
  CHECK(ya != yc);
}

TEST_CASE("unet: float and double agree and repeated steps reuse the same result") {
  TemporalUnetConfig c = tiny_config();
  TemporalUnet<double> nd(c, 9);
  TemporalUnet<float> nf(c, 9);
  Rng rng(10);
  const Batch b = make_batch(c, 4, rng);
  MatD yd;
  nd.forward(b.input(), yd);
  const nn::Matrix<float> xf = b.x.cast<float>(), condf = b.cond.cast<float>();
  diffusion::DenoiserInput<float> in;
  in.x = &xf;
  in.t = &b.t;
  in.traj_t = &b.traj_t;
  in.cond = &condf;
  nn::Matrix<float> yf, yf2;
  nf.forward(in, yf);
  CHECK((yf.cast<double>() - yd).cwiseAbs().maxCoeff() < 1e-4 * (1 + yd.cwiseAbs().maxCoeff()));
  // Backward twice accumulates twice the gradient.
  nn::zero_grads(nd.params());
  nd.forward(b.input(), yd);
  const MatD r = MatD::Ones(yd.rows(), yd.cols());
  nd.backward(r);
  std::vector<MatD> g1;
  for (auto* p : nd.params()) g1.push_back(p->grad);
  nd.backward(r);
  size_t i = 0;
  for (auto* p : nd.params()) CHECK((p->grad - 2 * g1[i++]).cwiseAbs().maxCoeff() < 1e-12);
  nf.forward(in, yf2);
  CHECK(yf2 == yf);
}
