// tdgr collect's library core: determinism, seeds, thread independence, only successes kept.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "trainer/collect.hpp"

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
