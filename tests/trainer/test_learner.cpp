// The paper's learner: parameter count, the runtime forward equals the trainer's batched forward,
// training lowers the loss, and the same seed gives bit-identical weights.
#include <doctest/doctest.h>

#include "runtime/mlp.hpp"
#include "runtime/rng.hpp"
#include "trainer/learner.hpp"

using namespace tdgr;

namespace {
nn::Matrix<float> random_batch(int rows, int cols, Rng& rng) {
  nn::Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(rng.uniform(-1, 1));
  return m;
}
}  // namespace

TEST_CASE("learner: 49 -> 512 x 4 -> 4 has exactly 815,620 parameters") {
  Learner learner(LearnerConfig{}, 1);
  CHECK(learner.num_params() == 815620);
  const MlpView v = learner.view();
  CHECK(v.num_layers == 5);
  CHECK(v.input_dim() == 49);
  CHECK(v.output_dim() == 4);
}

TEST_CASE("learner: the runtime's single-input forward matches the batched forward") {
  Learner learner(LearnerConfig{}, 2);
  Rng rng(3);
  const nn::Matrix<float> x = random_batch(64, 49, rng);
  nn::Matrix<float> y;
  learner.predict(x, y);
  const MlpView v = learner.view();
  std::vector<float> scratch(v.scratch_floats());
  double worst = 0;
  for (int r = 0; r < x.rows(); ++r) {
    float out[4];
    mlp_forward(v, x.row(r).data(), out, scratch.data());
    for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::fabs(out[k] - y(r, k))));
  }
  CHECK(worst < 1e-5);
}

TEST_CASE("learner: training lowers the loss and is deterministic") {
  auto train = [](std::uint64_t seed) {
    Learner learner(LearnerConfig{}, seed);
    Rng rng(9);
    const nn::Matrix<float> x = random_batch(32, 49, rng);
    const nn::Matrix<float> t = random_batch(32, 4, rng);
    const float first = learner.train_step(x, t);
    float last = first;
    for (int i = 0; i < 200; ++i) last = learner.train_step(x, t);
    CHECK(last < 0.2f * first);
    return learner.params()[0]->value;
  };
  const nn::Matrix<float> a = train(5), b = train(5), c = train(6);
  CHECK(a == b);
  CHECK_FALSE(a == c);
}
