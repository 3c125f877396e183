// tdgr collect's library core: determinism, seeds, thread independence, only successes kept.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "trainer/collect.hpp"
#include "trainer/evaluate.hpp"
#include "trainer/learner.hpp"

using namespace tdgr;

TEST_CASE("collect: same seed gives identical bytes on 1 or 2 threads and another seed differs") {
  CollectOptions opt;
  opt.tasks = {"push", "handle-press-side"};
  opt.per_task = 4;
  opt.seed = 11;
  opt.threads = 2;
  const std::string a = serialize_dataset(collect_demonstrations(opt, nullptr));
  opt.threads = 1;
  const std::string b = serialize_dataset(collect_demonstrations(opt, nullptr));
  CHECK(a == b);
  opt.seed = 12;
  const Dataset other = collect_demonstrations(opt, nullptr);
  const Dataset first = parse_dataset(a, "a");
  REQUIRE(first.trajectories.size() == 8);
  REQUIRE(other.trajectories.size() == 8);
  // different placements: the puck's start position differs
  CHECK(first.trajectories[0].observations[4] != other.trajectories[0].observations[4]);
  for (const Trajectory& t : first.trajectories) {
    CHECK(t.success);
    CHECK(t.length >= 1);
    CHECK(t.length <= 200);
    for (float x : t.actions) {
      CHECK(x >= -1.0f);
      CHECK(x <= 1.0f);
    }
  }
}

TEST_CASE("collect: raw actions keep the expert's unclipped output") {
  CollectOptions opt;
  opt.tasks = {"push"};
  opt.per_task = 2;
  opt.clip_actions = false;
  const Dataset ds = collect_demonstrations(opt, nullptr);
  CHECK_FALSE(ds.actions_clipped);
  float biggest = 0;
  for (const Trajectory& t : ds.trajectories)
    for (float x : t.actions) biggest = std::max(biggest, std::fabs(x));
  CHECK(biggest > 1.0f);  // p = 10 on a 20 cm error saturates
}

TEST_CASE("collect: an unknown task is a clear error") {
  CollectOptions opt;
  opt.tasks = {"push", "pish"};
  CHECK_THROWS_WITH_AS(collect_demonstrations(opt, nullptr), doctest::Contains("unknown task 'pish'"),
                       std::runtime_error);
}

TEST_CASE(
    "reset obs metaworld: collected and evaluated with stale first frames, the same on 1 or 2 threads") {
  CollectOptions opt;
  opt.tasks = {"push", "handle-press-side"};
  opt.per_task = 3;
  opt.seed = 11;
  opt.reset_obs = ResetObs::metaworld;
  opt.threads = 2;
  const Dataset a = collect_demonstrations(opt, nullptr);
  opt.threads = 1;
  CHECK(serialize_dataset(a) == serialize_dataset(collect_demonstrations(opt, nullptr)));
  CHECK(a.reset_obs == ResetObs::metaworld);
  opt.reset_obs = ResetObs::fresh;
  const Dataset f = collect_demonstrations(opt, nullptr);
  REQUIRE(a.trajectories.size() == f.trajectories.size());
  for (size_t t = 0; t < a.trajectories.size(); ++t) {
    const Trajectory& m = a.trajectories[t];
    // the first frame's previous half is the attempt before's last frame, never the current frame
    bool stale = false;
    for (int i = 0; i < kFrameDim; ++i) stale |= m.observations[kFrameDim + i] != m.observations[i];
    CHECK(stale);
    // the current frames are those of the fresh episode with the same seed
    CHECK(m.seed == f.trajectories[t].seed);
    for (int i = 0; i < kFrameDim; ++i) CHECK(m.observations[i] == f.trajectories[t].observations[i]);
  }
  // the second kept trajectory's stale frame is the first one's final frame (the expert succeeded at once)
  if (a.trajectories[1].attempt == 0 && a.trajectories[0].task == a.trajectories[1].task)
    for (int i = 0; i < kFrameDim; ++i)
      CHECK(a.trajectories[1].observations[kFrameDim + i] == a.trajectories[0].final_observation[i]);

  // evaluation runs a task's episodes in order from a brand-new frame (a smoke of that path: an untrained
  // policy fails every episode, so only a crash or a thread-dependent step count would show here)
  LearnerConfig lc;
  Learner policy(lc, 1);
  EvalOptions eo;
  eo.episodes = 3;
  eo.max_steps = 20;
  eo.reset_obs = ResetObs::metaworld;
  Evaluator one(1), two(2);
  const std::vector<TaskEval> r1 = one.evaluate(policy.view(), {0, 5}, eo),
                              r2 = two.evaluate(policy.view(), {0, 5}, eo);
  const std::vector<TaskEval> again = two.evaluate(policy.view(), {0, 5}, eo);  // objects reused
  REQUIRE(r1.size() == 2);
  for (size_t i = 0; i < r1.size(); ++i) {
    CHECK(r1[i].successes == r2[i].successes);
    CHECK(r1[i].steps == r2[i].steps);
    CHECK(again[i].steps == r2[i].steps);
  }
}
