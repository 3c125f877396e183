#include <doctest/doctest.h>

#include <string>

#include "tdgr/task_registry.hpp"

using namespace tdgr;

TEST_CASE("registry: the CW10 order, -v2 names, and unknown names") {
  const char* cw10[] = {"hammer",       "push-wall",         "faucet-close", "push-back",
                        "stick-pull",   "handle-press-side", "push",         "shelf-place",
                        "window-close", "peg-unplug-side"};
  REQUIRE(task_count() == 10);
  for (int i = 0; i < 10; ++i) {
    CHECK(std::string(task_entry(i).info.name) == cw10[i]);
    CHECK(task_entry(i).info.index == i);
    CHECK(find_task(cw10[i]) == &task_entry(i));
    CHECK(find_task(std::string(cw10[i]) + "-v2") == &task_entry(i));
  }
  CHECK(find_task("push-v1") == nullptr);
  CHECK(find_task("") == nullptr);
  Status s;
  CHECK(create_task("pus", &s) == nullptr);
  CHECK(s.code == StatusCode::not_found);
  CHECK(std::string(s.what()) == "unknown task 'pus'; valid tasks: " + task_names());
}
