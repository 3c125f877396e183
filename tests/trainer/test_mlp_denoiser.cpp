// MlpDenoiser: shapes, parameter count of the reference configuration, a whole-network gradient check in
// double (tiny sizes, with and without the trajectory-time input), clone independence.
#include <doctest/doctest.h>

#include <vector>

#include "trainer/diffusion/mlp_denoiser.hpp"
#include "trainer/gradcheck.hpp"

using namespace tdgr;
using diffusion::DenoiserInput;
using diffusion::MlpDenoiser;
using diffusion::MlpDenoiserConfig;
using test::MatD;

namespace {

void check_whole_net(bool traj_time, int cond_dim) {
  MlpDenoiserConfig cfg;
  cfg.data_dim = 3;
  cfg.cond_dim = cond_dim;
  cfg.time_dim = 4;
  cfg.time_hidden = 6;
  cfg.traj_time = traj_time;
  cfg.hidden = {7, 5};
  MlpDenoiser<double> net(cfg);
  Rng rng(11 + static_cast<unsigned>(traj_time));
  net.init(rng);
  const int B = 5;
  MatD x = test::random_matrix(B, cfg.data_dim, rng);
  MatD cond = test::random_matrix(B, std::max(1, cond_dim), rng, 0, 1);
  std::vector<double> t = {0, 3, 17, 250, 999}, traj = {0, 1, 5, 40, 80};
  DenoiserInput<double> in;
  in.x = &x;
  in.t = &t;
  in.cond = cond_dim > 0 ? &cond : nullptr;
  in.traj_t = traj_time ? &traj : nullptr;
  MatD eps;
  net.forward(in, eps);
  REQUIRE(eps.rows() == B);
  REQUIRE(eps.cols() == cfg.data_dim);
  const MatD r = test::random_matrix(B, cfg.data_dim, rng);
  nn::zero_grads(net.params());
  net.backward(r);
  auto loss = [&] {
    MatD out;
    net.forward(in, out);
    return (out.array() * r.array()).sum();
  };
  for (nn::Param<double>* p : net.params()) {
    const MatD g = p->grad;
    test::check_gradient(p->name, p->value, g, loss, 1e-6);
  }
}

}  // namespace

TEST_CASE("MlpDenoiser: whole-network gradient check in double") {
  SUBCASE("with cond, no trajectory time") { check_whole_net(false, 2); }
  SUBCASE("with cond and trajectory time") { check_whole_net(true, 2); }
  SUBCASE("unconditional, trajectory time") { check_whole_net(true, 0); }
}

TEST_CASE("MlpDenoiser: reference sizes and parameter count") {
  MlpDenoiserConfig cfg;  // CRIL's start-state generator: 39 + 10 + 32 = 81 inputs
  MlpDenoiser<float> net(cfg);
  CHECK(net.input_dim() == 81);
  // time MLP 32->128->32, then 81->128->256->512->1024->1024->512->256->128->39
  const long long time_mlp = (32 * 128 + 128) + (128 * 32 + 32);
  const std::vector<int> sizes = {81, 128, 256, 512, 1024, 1024, 512, 256, 128, 39};
  long long mlp = 0;
  for (size_t i = 0; i + 1 < sizes.size(); ++i)
    mlp += static_cast<long long>(sizes[i]) * sizes[i + 1] + sizes[i + 1];
  CHECK(nn::count_params(net.params()) == time_mlp + mlp);
  cfg.traj_time = true;
  MlpDenoiser<float> with_traj(cfg);
  CHECK(with_traj.input_dim() == 113);
  CHECK(nn::count_params(with_traj.params()) == 2 * time_mlp + mlp + 32LL * 128);
}

TEST_CASE("MlpDenoiser: clone is a deep copy and input errors are reported") {
  MlpDenoiserConfig cfg;
  cfg.data_dim = 2;
  cfg.cond_dim = 0;
  cfg.time_dim = 8;
  cfg.time_hidden = 16;
  cfg.hidden = {16, 16};
  MlpDenoiser<float> net(cfg);
  Rng rng(3);
  net.init(rng);
  auto copy = net.clone();
  nn::Matrix<float> x = test::random_matrix(4, 2, rng).cast<float>(), a, b;
  std::vector<double> t = {1, 2, 3, 4};
  DenoiserInput<float> in;
  in.x = &x;
  in.t = &t;
  net.forward(in, a);
  copy->forward(in, b);
  CHECK(a == b);
  copy->params()[0]->value.setZero();
  net.forward(in, a);
  copy->forward(in, b);
  CHECK(a != b);
  nn::Matrix<float> wrong(4, 3);
  in.x = &wrong;
  CHECK_THROWS_AS(net.forward(in, a), std::invalid_argument);
}
