// The run's time-left estimate: known work at measured rates, learner and generator side by side.
#include <doctest/doctest.h>

#include "trainer/run_eta.hpp"

using namespace tdgr;

TEST_CASE("run time left: the remaining stages' work at the measured rates") {
  // Stage 0: learner only; stages 1-3: replay, a learner four times as long, a generator beside it.
  std::vector<StageWork> w(4);
  w[0] = {1000, 100, 0, 10};
  for (int s = 1; s < 4; ++s) w[s] = {4000, 100, 500, 10};
  RunEta eta(w, true);
  // Stage 0 measured: learner 1000 samples in 10 s, generator 100 steps in 20 s, 10 episodes in 2 s.
  eta.stage_done(0, 0, 10, 20, 2);
  // Next stages: replay at the prior rate, then max(learner 40 s, generator 20 s) + eval 2 s.
  const double replay = eta.predicted(1) - 42;
  CHECK(replay > 0);
  CHECK(eta.remaining(1, 0) == doctest::Approx(3 * eta.predicted(1)));
  // 30 s into stage 1, a stage and the rest of this one are left.
  CHECK(eta.remaining(1, 30) == doctest::Approx(eta.predicted(1) - 30 + 2 * eta.predicted(1)));
  // Measured replay replaces the prior: 500 states in 5 s.
  eta.stage_done(1, 5, 40, 20, 2);
  CHECK(eta.predicted(2) == doctest::Approx(5 + 40 + 2));
  // Not concurrent: learner and generator add up.
  RunEta serial(w, false);
  serial.stage_done(0, 0, 10, 20, 2);
  serial.stage_done(1, 5, 40, 20, 2);
  CHECK(serial.predicted(2) == doctest::Approx(5 + 40 + 20 + 2));
}

TEST_CASE("run time left: before any stage is finished, the running stage's live rate") {
  std::vector<StageWork> w(3, StageWork{10000, 0, 0, 0});
  RunEta eta(w, false);
  eta.learner_at(0.5, 50);  // half of 10000 samples in 50 s
  CHECK(eta.remaining(0, 50) == doctest::Approx(50 + 100 + 100));
}
