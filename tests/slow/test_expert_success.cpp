// Issue 3's acceptance figure: each scripted expert over 100 seeded episodes of at most 200 steps
// reaches >= 0.95 success, >= 0.98 on average, with a mean length within +-30% of the t-DGR data.
#include <doctest/doctest.h>

#include <string>

#include "runtime/task_test_util.hpp"
#include "tdgr/control_loop.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/expert_reference.hpp"

using namespace tdgr;

TEST_CASE("experts: success and episode length against the reference, 100 episodes per task") {
  double success_sum = 0;
  for (int i = 0; i < task_count(); ++i) {
    const TaskEntry& e = task_entry(i);
    const std::string name = e.info.name;
    CAPTURE(name);
    auto task = test::make(e.info.name);
    ExpertController expert(e.expert);
    int successes = 0;
    long length_sum = 0;
    for (int ep = 0; ep < 100; ++ep) {
      const EpisodeResult r = run_episode(*task, expert, derive_seed(derive_seed(1, "eval"), ep));
      CHECK(r.faults == 0);
      if (r.success) ++successes, length_sum += r.steps;
    }
    const double rate = successes / 100.0;
    const double mean = successes ? double(length_sum) / successes : 0.0;
    const ExpertReference* ref = find_expert_reference(name);
    REQUIRE(ref);
    MESSAGE(name << ": success " << rate << ", mean length " << mean << " (t-DGR " << ref->tdgr_mean_length
                 << ")");
    CHECK(rate >= 0.95);
    CHECK(mean >= 0.7 * ref->tdgr_mean_length);
    CHECK(mean <= 1.3 * ref->tdgr_mean_length);
    success_sum += rate;
  }
  CHECK(success_sum / task_count() >= 0.98);
}
