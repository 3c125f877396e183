// The learner's own kernels and its threaded step: gradients and Adam steps agree with the reference
// layers (nn::Linear, ReLU, MSE, nn::Adam), and the step is deterministic. Every sum is taken in a fixed
// order that does not depend on the thread count (dx's as two fixed halves, added in a fixed order), so
// results are bit-identical on every run and for every thread count: the tests check exact equality
// between runs and between 1, 2 and 3 threads, not a tolerance.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tdgr/mlp.hpp"
#include "tdgr/rng.hpp"
#include "trainer/gradcheck.hpp"
#include "trainer/learner.hpp"
#include "trainer/nn/activations.hpp"
#include "trainer/nn/adam.hpp"
#include "trainer/nn/linear.hpp"
#include "trainer/nn/losses.hpp"

using namespace tdgr;

namespace {

LearnerConfig config(int threads) {
  LearnerConfig c;
  c.threads = threads;
  return c;
}

// Dimensions that fill no packet or block evenly, to reach every ragged edge of the kernels.
LearnerConfig odd_config(int threads) {
  LearnerConfig c;
  c.input_dim = 5;
  c.hidden = {37, 20, 67};
  c.output_dim = 3;
  c.lr = 1e-3;
  c.threads = threads;
  return c;
}

struct Batch {
  nn::Matrix<float> x, t;
};

// Batches of the given sizes, in that order.
std::vector<Batch> batches(const LearnerConfig& c, const std::vector<int>& sizes, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Batch> out;
  for (int n : sizes)
    out.push_back(
        {test::random_matrix<float>(n, c.input_dim, rng), test::random_matrix<float>(n, c.output_dim, rng)});
  return out;
}

struct Trace {
  std::vector<float> losses;
  std::vector<nn::Matrix<float>> values, m, v;
};

Trace train(const LearnerConfig& c, const std::vector<Batch>& data, int epochs) {
  Learner learner(c, 11);
  Trace tr;
  for (int e = 0; e < epochs; ++e)
    for (const Batch& b : data) tr.losses.push_back(learner.train_step(b.x, b.t));
  for (auto* p : learner.params()) tr.values.push_back(p->value);
  tr.m = learner.optimizer().first_moments();
  tr.v = learner.optimizer().second_moments();
  return tr;
}

void check_identical(const Trace& a, const Trace& b) {
  REQUIRE(a.losses.size() == b.losses.size());
  for (size_t i = 0; i < a.losses.size(); ++i) CHECK(a.losses[i] == b.losses[i]);
  REQUIRE(a.values.size() == b.values.size());
  for (size_t i = 0; i < a.values.size(); ++i) {
    CHECK(a.values[i] == b.values[i]);
    CHECK(a.m[i] == b.m[i]);
    CHECK(a.v[i] == b.v[i]);
  }
}

// The same network on the reference layers, from the learner's initial weights.
struct Reference {
  std::vector<nn::Linear<float>> layers;
  nn::Adam<float> adam;
  std::vector<nn::Matrix<float>> z, h, dh;
  nn::Matrix<float> dz;

  Reference(Learner& learner, const LearnerConfig& c) {
    const nn::ParamList<float> ps = learner.params();
    int in = c.input_dim;
    for (size_t i = 0; i <= c.hidden.size(); ++i) {
      const int out = i < c.hidden.size() ? c.hidden[i] : c.output_dim;
      layers.emplace_back(in, out, "ref" + std::to_string(i));
      layers.back().weight.value = ps[2 * i]->value;
      layers.back().bias.value = ps[2 * i + 1]->value;
      in = out;
    }
    adam = nn::Adam<float>(params(), nn::AdamConfig{c.lr, 0.9, 0.999, 1e-8});
    z.resize(layers.size());
    h.resize(layers.size());
    dh.resize(layers.size());
  }
  nn::ParamList<float> params() {
    nn::ParamList<float> ps;
    for (auto& l : layers)
      for (auto* p : l.params()) ps.push_back(p);
    return ps;
  }
  float gradients(const nn::Matrix<float>& x, const nn::Matrix<float>& t) {
    const size_t n = layers.size();
    nn::ReLU relu;
    for (size_t l = 0; l < n; ++l) {
      layers[l].forward(l == 0 ? x : h[l - 1], z[l]);
      if (l + 1 < n) relu.forward(z[l], h[l]);
    }
    nn::zero_grads(params());
    const float loss = nn::mse_loss(z[n - 1], t, &dz);
    for (size_t l = n; l-- > 0;) {
      if (l + 1 < n) relu.backward(z[l], h[l], dh[l], dz);
      layers[l].backward(l == 0 ? x : h[l - 1], dz, l > 0 ? &dh[l - 1] : nullptr);
    }
    return loss;
  }
  float step(const nn::Matrix<float>& x, const nn::Matrix<float>& t) {
    const float loss = gradients(x, t);
    adam.step();
    return loss;
  }
};

double rel_diff(const nn::Matrix<float>& a, const nn::Matrix<float>& b) {
  const double scale = std::max<double>(b.norm(), 1e-30);
  return (a - b).norm() / scale;
}

}  // namespace

TEST_CASE("learner threads: threads=2 gives bit-identical weights across two runs") {
  const LearnerConfig c = config(2);
  const auto data = batches(c, {32, 32, 32, 32}, 1);
  check_identical(train(c, data, 5), train(c, data, 5));
}

TEST_CASE("learner threads: threads=2 and threads=1 are bit-identical (losses, weights, moments)") {
  const auto data = batches(config(1), {32, 32, 32, 32, 32}, 2);
  const Trace one = train(config(1), data, 4);
  check_identical(one, train(config(2), data, 4));
  check_identical(one, train(config(3), data, 1 * 4));
}

TEST_CASE("learner threads: adaptive threads (steps on 1 or 2 threads) change no bit") {
  LearnerConfig adaptive = config(2);
  adaptive.adaptive_threads = true;
  const auto data = batches(config(1), {32, 32, 7, 32, 32, 32, 32, 32}, 8);
  check_identical(train(config(1), data, 6), train(adaptive, data, 6));  // 48 steps: both ways are taken
}

TEST_CASE("learner threads: batches of 7, 1 and mixed sizes train identically on 1 and 2 threads") {
  const auto data = batches(config(1), {7, 1, 32, 33, 7, 1, 32}, 3);
  check_identical(train(config(1), data, 3), train(config(2), data, 3));
}

TEST_CASE("learner threads: ragged dimensions (5 -> 37, 20, 67 -> 3) on 1, 2 and 3 threads") {
  const auto data = batches(odd_config(1), {7, 1, 32, 19}, 4);
  const Trace one = train(odd_config(1), data, 3);
  check_identical(one, train(odd_config(2), data, 3));
  check_identical(one, train(odd_config(3), data, 3));
}

TEST_CASE("learner threads: gradients match the reference layers") {
  for (const LearnerConfig& c : {config(2), odd_config(2)}) {
    for (int rows : {32, 7, 1}) {
      CAPTURE(c.input_dim);
      CAPTURE(rows);
      Learner learner(c, 21);
      Reference ref(learner, c);
      const auto data = batches(c, {rows}, 5 + static_cast<std::uint64_t>(rows));
      const float loss = learner.compute_gradients(data[0].x, data[0].t);
      const float ref_loss = ref.gradients(data[0].x, data[0].t);
      CHECK(loss == doctest::Approx(ref_loss).epsilon(1e-5));
      const nn::ParamList<float> ps = learner.params(), rs = ref.params();
      for (size_t i = 0; i < ps.size(); ++i) {
        CAPTURE(ps[i]->name);
        CHECK(rel_diff(ps[i]->grad, rs[i]->grad) < 1e-5);
      }
    }
  }
}

TEST_CASE("learner threads: Adam steps follow the reference step for step") {
  for (const LearnerConfig& c : {config(2), odd_config(1)}) {
    CAPTURE(c.input_dim);
    Learner learner(c, 31);
    Reference ref(learner, c);
    const auto data = batches(c, {32, 7, 1, 32, 32, 7}, 6);
    for (int e = 0; e < 2; ++e)
      for (const Batch& b : data) {
        const float loss = learner.train_step(b.x, b.t);
        const float ref_loss = ref.step(b.x, b.t);
        CHECK(std::fabs(loss - ref_loss) <= 1e-5 * std::fabs(ref_loss));
      }
    CHECK(learner.optimizer().steps() == ref.adam.steps());
    const nn::ParamList<float> ps = learner.params(), rs = ref.params();
    for (size_t i = 0; i < ps.size(); ++i) {
      CAPTURE(ps[i]->name);
      CHECK(rel_diff(ps[i]->value, rs[i]->value) < 1e-5);
    }
  }
}

TEST_CASE("learner threads: predict equals the runtime forward for batches of 1, 7 and 300") {
  for (const LearnerConfig& c : {config(2), odd_config(2)}) {
    Learner learner(c, 41);
    const MlpView v = learner.view();
    std::vector<float> scratch(v.scratch_floats()), out(static_cast<size_t>(c.output_dim));
    for (int rows : {1, 7, 300}) {
      Rng rng(static_cast<std::uint64_t>(rows));
      const nn::Matrix<float> x = test::random_matrix<float>(rows, c.input_dim, rng);
      nn::Matrix<float> y;
      learner.predict(x, y);
      REQUIRE(y.rows() == rows);
      REQUIRE(y.cols() == c.output_dim);
      double worst = 0;
      for (int r = 0; r < rows; ++r) {
        mlp_forward(v, x.row(r).data(), out.data(), scratch.data());
        for (int k = 0; k < c.output_dim; ++k) worst = std::max(worst, double(std::fabs(out[k] - y(r, k))));
      }
      CHECK(worst < 1e-5);
    }
  }
}

TEST_CASE("learner threads: predict_rows labels a row range as predict labels those rows alone") {
  // A replay is labelled in the tail of the stage's training set: its rows must get the arithmetic they
  // would get as a set of their own, across predict's 256-row chunks, bit for bit.
  Learner learner(odd_config(2), 43);
  Rng rng(44);
  const nn::Matrix<float> all = test::random_matrix<float>(700, odd_config(2).input_dim, rng);
  for (const auto& range : {std::pair<Eigen::Index, Eigen::Index>{0, 700}, {37, 600}, {450, 250}, {699, 1}}) {
    const Eigen::Index first = range.first, count = range.second;
    CAPTURE(first);
    const nn::Matrix<float> part = all.middleRows(first, count);
    nn::Matrix<float> alone,
        tail = nn::Matrix<float>::Constant(all.rows(), learner.config().output_dim, -7.0f);
    learner.predict(part, alone);
    learner.predict_rows(all, first, count, tail);
    CHECK(tail.middleRows(first, count) == alone);
    CHECK((tail.topRows(first).array() == -7.0f).all());  // rows outside the range are left alone
    CHECK((tail.bottomRows(all.rows() - first - count).array() == -7.0f).all());
  }
  nn::Matrix<float> wrong(3, learner.config().output_dim);
  CHECK_THROWS_AS(learner.predict_rows(all, 0, 10, wrong), std::logic_error);
  nn::Matrix<float> y(all.rows(), learner.config().output_dim);
  CHECK_THROWS_AS(learner.predict_rows(all, 690, 20, y), std::logic_error);
}

TEST_CASE("learner threads: a learner's workers start and stop cleanly, idle or after work") {
  for (int i = 0; i < 50; ++i) {
    Learner idle(odd_config(2), 1);
    Learner busy(odd_config(2 + i % 2), 2);
    const auto data = batches(odd_config(2), {3}, 7);
    busy.train_step(data[0].x, data[0].t);
  }
  CHECK(true);
}
