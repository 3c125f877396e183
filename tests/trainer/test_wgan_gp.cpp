// The WGAN-GP generators (trainer/gan/wgan_gp.hpp): the critic's input gradient, the gradient penalty's
// derivative with respect to every critic weight, and the generator's backward, each against central
// differences in double precision; and a small GAN whose samples match each task's data in mean and
// spread (judged by its samples, not its loss).
#include <doctest/doctest.h>

#include <cmath>

#include "tdgr/rng.hpp"
#include "trainer/gan/wgan_gp.hpp"
#include "trainer/gradcheck.hpp"

using namespace tdgr;
using tdgr::test::random_matrix;
using namespace tdgr::gan;

namespace {

GanConfig tiny(bool time_conditioned) {
  GanConfig c;
  c.state_dim = 3;
  c.num_tasks = 2;
  c.noise_dim = 4;
  c.time_conditioned = time_conditioned;
  c.time_dim = 4;
  c.time_hidden = 6;
  c.generator_hidden = {5, 6, 4};
  c.critic_hidden = {7, 5};
  return c;
}

const std::vector<int> kTask{0, 1, 1, 0};
const std::vector<double> kTime{0, 3, 17, 40};

}  // namespace

TEST_CASE(
    "wgan-gp: the critic's input gradient and the penalty's weight gradient match central differences") {
  for (bool timed : {false, true}) {
    CAPTURE(timed);
    Rng rng(1);
    Critic<double> critic(tiny(timed), rng);
    const nn::Matrix<double> x = random_matrix(4, 3, rng);
    nn::Matrix<double> d, dx;
    // input gradient of sum_b D_b
    critic.forward(x, kTask, kTime, d);
    nn::zero_grads(critic.params());
    critic.backward(nn::Matrix<double>::Ones(4, 1), &dx);
    const double h = 1e-6;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      nn::Matrix<double> xp = x, xm = x, dp, dm;
      xp.data()[i] += h;
      xm.data()[i] -= h;
      critic.forward(xp, kTask, kTime, dp);
      critic.forward(xm, kTask, kTime, dm);
      CHECK(dx.data()[i] == doctest::Approx((dp.sum() - dm.sum()) / (2 * h)).epsilon(1e-6));
    }
    // the penalty is lambda mean (|dD/dx| - 1)^2 of that gradient
    const double lambda = 10;
    double expect = 0;
    for (Eigen::Index r = 0; r < 4; ++r) expect += std::pow(dx.row(r).norm() - 1, 2);
    nn::zero_grads(critic.params());
    const double p = critic.gradient_penalty(x, kTask, kTime, lambda);
    CHECK(p == doctest::Approx(lambda * expect / 4).epsilon(1e-12));
    // its derivative with respect to every weight, bias and time-embedding parameter
    int checked = 0, nonzero = 0;
    std::vector<nn::Matrix<double>> grads;  // before the differences below add to them
    for (nn::Param<double>* q : critic.params()) grads.push_back(q->grad);
    size_t qi = 0;
    for (nn::Param<double>* q : critic.params()) {
      const nn::Matrix<double> analytic = grads[qi++];
      for (Eigen::Index i = 0; i < q->value.size(); ++i) {
        const double keep = q->value.data()[i];
        q->value.data()[i] = keep + h;
        const double up = critic.gradient_penalty(x, kTask, kTime, lambda);
        q->value.data()[i] = keep - h;
        const double down = critic.gradient_penalty(x, kTask, kTime, lambda);
        q->value.data()[i] = keep;
        const double fd = (up - down) / (2 * h);
        CAPTURE(q->name);
        CHECK(analytic.data()[i] == doctest::Approx(fd).epsilon(1e-5).scale(1e-3));
        ++checked;
        nonzero += std::fabs(fd) > 1e-6;
      }
    }
    CHECK(checked > 80);
    CHECK(nonzero > 50);
  }
}

TEST_CASE("wgan-gp: the critic's and the generator's weight gradients match central differences") {
  for (bool timed : {false, true}) {
    CAPTURE(timed);
    Rng rng(2);
    const GanConfig cfg = tiny(timed);
    Critic<double> critic(cfg, rng);
    Generator<double> gen(cfg, rng);
    const nn::Matrix<double> z = random_matrix(4, cfg.noise_dim, rng);
    const nn::Matrix<double> w = random_matrix(4, cfg.state_dim, rng);  // loss = sum(w . G(z)) + sum D(G(z))
    auto loss = [&]() {
      nn::Matrix<double> x, d;
      gen.forward(z, kTask, kTime, x);  // training mode: batch statistics
      critic.forward(x, kTask, kTime, d);
      return (w.array() * x.array()).sum() + d.sum();
    };
    nn::zero_grads(critic.params());
    nn::zero_grads(gen.params());
    nn::Matrix<double> x, d, dx;
    gen.forward(z, kTask, kTime, x);
    critic.forward(x, kTask, kTime, d);
    critic.backward(nn::Matrix<double>::Ones(4, 1), &dx);
    gen.backward(dx + w);
    const double h = 1e-6;
    std::vector<nn::Param<double>*> all = critic.params();
    for (auto* q : gen.params()) all.push_back(q);
    int checked = 0;
    std::vector<nn::Matrix<double>> grads;
    for (nn::Param<double>* q : all) grads.push_back(q->grad);
    size_t qi = 0;
    for (nn::Param<double>* q : all) {
      const nn::Matrix<double> analytic = grads[qi++];
      for (Eigen::Index i = 0; i < q->value.size(); ++i) {
        const double keep = q->value.data()[i];
        q->value.data()[i] = keep + h;
        const double up = loss();
        q->value.data()[i] = keep - h;
        const double down = loss();
        q->value.data()[i] = keep;
        CAPTURE(q->name);
        CHECK(analytic.data()[i] == doctest::Approx((up - down) / (2 * h)).epsilon(1e-5).scale(1e-3));
        ++checked;
      }
    }
    CHECK(checked > 200);
  }
}

TEST_CASE("wgan-gp: a small GAN's samples have each task's mean and spread, at each timestep") {
  GanConfig cfg = tiny(true);
  cfg.state_dim = 39;  // the windows' width
  cfg.num_tasks = 10;
  cfg.time_dim = 16;  // enough frequencies to tell timesteps 0 .. 20 apart smoothly
  cfg.time_hidden = 32;
  cfg.generator_hidden = {32, 64, 64};
  cfg.critic_hidden = {64, 32};
  cfg.lr = 1e-3;
  cfg.beta1 = 0.5;
  StateGan gan(cfg, 3);
  // task 0: mean 0.4 + 0.3 * (t / 20), spread 0.05; task 1: mean -0.3, spread 0.15 (every channel)
  WindowSet data;
  data.horizon = 1;
  const int n = 2000;
  data.resize(n);
  Rng rng(4);
  for (int i = 0; i < n; ++i) {
    const int k = i % 2;
    const int t = static_cast<int>(rng.next_u64() % 21);
    for (int c = 0; c < 39; ++c) {
      const double u = rng.uniform(-1, 1) * std::sqrt(3.0);  // unit variance
      data.x(i, c) = static_cast<float>(k == 0 ? 0.4 + 0.3 * t / 20.0 + 0.05 * u : -0.3 + 0.15 * u);
    }
    data.cond.row(i).setZero();
    data.cond(i, k) = 1;
    data.task[static_cast<size_t>(i)] = k;
    data.start[static_cast<size_t>(i)] = t;
  }
  gan.train(data, 20000, 5, {});
  for (int k = 0; k < 2; ++k)
    for (int t : {0, 20}) {
      CAPTURE(k);
      CAPTURE(t);
      const WindowSet s = gan.sample(std::vector<int>(400, k), std::vector<double>(400, t), 6);
      const double want_mean = k == 0 ? 0.4 + 0.3 * t / 20.0 : -0.3, want_sd = k == 0 ? 0.05 : 0.15;
      const double mean = s.x.cast<double>().mean();
      const double sd = std::sqrt((s.x.cast<double>().array() - mean).square().mean());
      MESSAGE("task " << k << " t " << t << ": mean " << mean << " (data " << want_mean << "), spread " << sd
                      << " (data " << want_sd << ")");
      CHECK(std::fabs(mean - want_mean) < 0.04);
      CHECK(sd > 0.7 * want_sd);  // neither collapsed nor the marginal over timesteps
      CHECK(sd < 1.4 * want_sd);
    }
}
