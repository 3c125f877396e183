// The paper's learner: parameter count, the runtime forward equals the trainer's batched forward,
// training lowers the loss, and the same seed gives bit-identical weights.
#include <doctest/doctest.h>

#include "tdgr/mlp.hpp"
#include "tdgr/rng.hpp"
#include "trainer/gradcheck.hpp"
#include "trainer/learner.hpp"
#include "trainer/train_loop.hpp"

using namespace tdgr;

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
  const nn::Matrix<float> x = test::random_matrix<float>(64, 49, rng);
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
    const nn::Matrix<float> x = test::random_matrix<float>(32, 49, rng);
    const nn::Matrix<float> t = test::random_matrix<float>(32, 4, rng);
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

TEST_CASE("learner schedule: the cosine falls from the lr to 0, and train_epochs follows it step by step") {
  CHECK(scheduled_lr(LrSchedule::Constant, 1e-4, 7, 10) == 1e-4);
  CHECK(scheduled_lr(LrSchedule::Cosine, 1e-4, 0, 10) == 1e-4);
  CHECK(scheduled_lr(LrSchedule::Cosine, 1e-4, 5, 10) == doctest::Approx(0.5e-4).epsilon(1e-12));
  CHECK(scheduled_lr(LrSchedule::Cosine, 1e-4, 9, 10) < 0.03e-4);
  CHECK(parse_choice<LrSchedule>("cosine") == LrSchedule::Cosine);
  CHECK_THROWS_WITH(parse_choice<LrSchedule>("linear"),
                    "--lr-schedule: unknown schedule 'linear'; valid: constant, cosine");

  // One sample, so that every epoch is one batch in the same order: 4 epochs are 4 steps, at lr times
  // 1, (1 + cos(pi/4))/2, 1/2 and (1 + cos(3pi/4))/2, and the same steps by hand give the same bits.
  Rng rng(4);
  SampleSet one{test::random_matrix<float>(1, 49, rng), test::random_matrix<float>(1, 4, rng)};
  Learner scheduled(LearnerConfig{}, 8), by_hand(LearnerConfig{}, 8);
  train_epochs(scheduled, one, 4, 32, 1, {}, LrSchedule::Cosine);
  for (int k = 0; k < 4; ++k) {
    by_hand.optimizer().set_lr(scheduled_lr(LrSchedule::Cosine, 1e-4, k, 4));
    by_hand.train_step(one.inputs, one.targets);
  }
  CHECK(scheduled.params()[0]->value == by_hand.params()[0]->value);
  CHECK(scheduled.params()[4]->value == by_hand.params()[4]->value);
  CHECK(scheduled.optimizer().lr() == 1e-4);  // left as found, for the next stage's call

  Learner constant(LearnerConfig{}, 8);
  train_epochs(constant, one, 4, 32, 1, {}, LrSchedule::Constant);
  CHECK_FALSE(constant.params()[0]->value == scheduled.params()[0]->value);
}
