// Every task's scripted expert succeeds without faults, in an episode length near the reference data's
// (cw10-tasks.md table 4), and leaves the scene in the state its task asks for. One row a task.
#include <string>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

namespace {

struct ExpertCase {
  const char* task;
  std::uint64_t first_seed;  // seeds first_seed .. first_seed + seeds - 1
  int seeds;
  int min_steps, max_steps;  // a short success would say the success test fires too early
  int end_slot;              // an observation slot that must end above end_above, or -1
  double end_above;          // the least value that slot may end at
};

constexpr ExpertCase kExpertCases[] = {
    {"push-wall", 1000, 5, 50, 130, -1, 0},
    {"faucet-close", 0, 5, 40, 119, -1, 0},
    {"push-back", 1000, 5, 40, 130, -1, 0},
    {"handle-press-side", 0, 5, 25, 99, -1, 0},
    {"push", 0, 5, 31, 99, -1, 0},
    {"window-close", 0, 5, 50, 119, -1, 0},
    {"hammer", 1000, 5, 45, 100, -1, 0},
    {"peg-unplug-side", 0, 5, 60, 200, -1, 0},
    // it ends holding the block above the upper board (top at z 0.25)
    {"shelf-place", 0, 4, 60, 130, 6, 0.27},
    // the thermos was dragged: the insertion site moved at least 0.1 in +x from 0.2
    {"stick-pull", 0, 3, 60, 160, 11, 0.3},
};

// The row of a registered task, or nullptr.
const ExpertCase* expert_case(const char* name) {
  for (const ExpertCase& c : kExpertCases)
    if (std::string(c.task) == name) return &c;
  return nullptr;
}

}  // namespace

TEST_CASE("experts: every registered task's scripted expert succeeds on its seeds, within its lengths") {
  for (int i = 0; i < task_count(); ++i) {
    const TaskEntry& entry = task_entry(i);
    CAPTURE(std::string(entry.info.name));
    const ExpertCase* c = expert_case(entry.info.name);
    REQUIRE_MESSAGE(c, "a task without a row in kExpertCases");
    auto task = test::make(entry.info.name);
    ExpertController expert(entry.expert);
    for (std::uint64_t seed = c->first_seed; seed < c->first_seed + c->seeds; ++seed) {
      CAPTURE(seed);
      const EpisodeResult r = run_episode(*task, expert, seed);
      CHECK(r.success);
      CHECK(r.faults == 0);
      CHECK(r.steps >= c->min_steps);
      CHECK(r.steps <= c->max_steps);
      if (c->end_slot >= 0) CHECK(task->observation()[c->end_slot] > c->end_above);
    }
  }
}
