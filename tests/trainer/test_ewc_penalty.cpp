// oEWC's anchor: the Fisher is the reference's, the online decay folds stages as documented, the penalty's
// gradient matches finite differences of its value, and a checkpoint restores it exactly.
#include <doctest/doctest.h>

#include <cmath>

#include "tdgr/rng.hpp"
#include "trainer/random_samples.hpp"
#include "trainer/regularizers/ewc_penalty.hpp"
#include "trainer/train_loop.hpp"

using namespace tdgr;

namespace {

using test::random_samples;

LearnerConfig small_learner() { return test::small_learner({6, 5}); }

}  // namespace

TEST_CASE("ewc: the Fisher is the mean over in-order minibatches of the squared minibatch gradient") {
  Learner learner(small_learner(), 1);
  Rng rng(2);
  const SampleSet data = random_samples(70, rng);  // batches of 32, 32 and 6
  const std::vector<nn::Matrix<float>> fisher = empirical_fisher(learner, data, 32);
  const nn::ParamList<float> params = learner.params();
  REQUIRE(fisher.size() == params.size());
  std::vector<nn::Matrix<double>> expect;
  for (const auto* p : params) expect.push_back(nn::Matrix<double>::Zero(p->value.rows(), p->value.cols()));
  for (int start : {0, 32, 64}) {
    const int b = std::min(32, 70 - start);
    learner.compute_gradients(data.inputs.middleRows(start, b), data.targets.middleRows(start, b));
    for (size_t i = 0; i < params.size(); ++i)
      expect[i] += params[i]->grad.cast<double>().array().square().matrix();
  }
  for (size_t i = 0; i < params.size(); ++i) {
    CAPTURE(params[i]->name);
    const nn::Matrix<double> e = expect[i] / 3.0;
    CHECK((fisher[i].cast<double>() - e).cwiseAbs().maxCoeff() <= 1e-6 * (1 + e.cwiseAbs().maxCoeff()));
    CHECK(e.maxCoeff() > 0);
  }
}

TEST_CASE("ewc: consolidating twice gives gamma F1 + F2 and anchors the latest weights") {
  Learner learner(small_learner(), 3);
  Rng rng(4);
  const SampleSet a = random_samples(40, rng), b = random_samples(40, rng);
  EwcPenalty penalty;
  CHECK(!penalty.active());
  CHECK(penalty.value(learner, 100) == 0);
  const std::vector<nn::Matrix<float>> f1 = empirical_fisher(learner, a, 16);
  penalty.consolidate(learner, a, 16, 0.5);
  train_epochs(learner, b, 2, 16, 5);  // the weights move
  const std::vector<nn::Matrix<float>> f2 = empirical_fisher(learner, b, 16);
  penalty.consolidate(learner, b, 16, 0.5);
  const nn::ParamList<float> params = learner.params();
  for (size_t i = 0; i < params.size(); ++i) {
    CHECK((penalty.fisher()[i].value - (0.5f * f1[i] + f2[i])).cwiseAbs().maxCoeff() <= 1e-7f);
    CHECK(penalty.anchor()[i].value == params[i]->value);
  }
  CHECK(penalty.value(learner, 100) == 0);  // at the anchor
}

TEST_CASE("ewc: the penalty's gradient matches central differences of its value") {
  Learner learner(small_learner(), 6);
  Rng rng(7);
  EwcPenalty penalty;
  penalty.consolidate(learner, random_samples(48, rng), 16, 1.0);
  train_epochs(learner, random_samples(48, rng), 3, 16, 8);  // away from the anchor
  const double lambda = 1e4;  // Fisher entries are small; scale the penalty to well above rounding
  const nn::ParamList<float> params = learner.params();
  nn::zero_grads(params);
  const double v = penalty.add_gradient(learner, lambda);
  CHECK(v == doctest::Approx(penalty.value(learner, lambda)));
  CHECK(v > 0);
  int checked = 0;
  for (nn::Param<float>* p : params) {
    for (Eigen::Index k = 0; k < p->value.size(); k += 7) {
      float& w = p->value.data()[k];
      const float w0 = w;
      const float h = 1e-2f * std::max(1.0f, std::abs(w0));
      w = w0 + h;
      const float up = w;
      const double v_up = penalty.value(learner, lambda);
      w = w0 - h;
      const float down = w;
      const double v_down = penalty.value(learner, lambda);
      w = w0;
      const double numeric = (v_up - v_down) / (static_cast<double>(up) - down);  // exact for a quadratic
      const double analytic = p->grad.data()[k];
      CAPTURE(p->name);
      CAPTURE(k);
      CHECK(analytic == doctest::Approx(numeric).epsilon(1e-3).scale(1e-6));
      ++checked;
    }
  }
  CHECK(checked > 20);
}

TEST_CASE("ewc: a checkpoint's state restores the same penalty, and a short tensor is refused") {
  Learner learner(small_learner(), 9);
  Rng rng(10);
  EwcPenalty penalty;
  penalty.consolidate(learner, random_samples(32, rng), 16, 1.0);
  train_epochs(learner, random_samples(32, rng), 1, 16, 11);
  const std::vector<ModelState> state = penalty.save_state();
  REQUIRE(state.size() == 2);
  EwcPenalty restored;
  restored.load_state(state, "ck");
  CHECK(restored.value(learner, 400) == penalty.value(learner, 400));
  std::vector<ModelState> broken = state;
  broken[0].params[0].data.pop_back();
  CHECK_THROWS_WITH(EwcPenalty().load_state(broken, "ck.tdgrc"), doctest::Contains("ck.tdgrc: ewc/fisher"));
  std::vector<ModelState> one = {state[0]};
  CHECK_THROWS_WITH(EwcPenalty().load_state(one, "ck.tdgrc"), doctest::Contains("needs both"));
}
