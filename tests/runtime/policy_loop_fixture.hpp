#pragma once
// The set-up every policy-loop test shares: a policy file loaded as the runtime loads it, and a task
// with a PolicyLoop initialised on an arena of exactly its plan.
#include <doctest/doctest.h>

#include <cstring>
#include <memory>
#include <string>

#include "aligned_arena.hpp"
#include "runtime/policy_test_util.hpp"
#include "runtime/task_test_util.hpp"
#include "tdgr/policy_loop.hpp"

namespace tdgr::test {

// The model of a file already in memory; it points into `file`, which must outlive it.
inline PolicyModel loaded_model(const AlignedBytes& file) {
  PolicyModel model;
  REQUIRE(load_policy(file.data(), file.size, &model).ok());
  return model;
}

// A policy file's bytes and the model loaded from them, kept together (the model points into them).
struct LoadedPolicy {
  AlignedBytes file;
  PolicyModel model;
  explicit LoadedPolicy(const std::string& bytes) : file(bytes), model(loaded_model(file)) {}
  explicit LoadedPolicy(const Learner& learner) : LoadedPolicy(policy_bytes(learner)) {}
  LoadedPolicy(const LoadedPolicy&) = delete;
  LoadedPolicy& operator=(const LoadedPolicy&) = delete;
};

inline RunPlan planned(const PolicyModel& model, const Task& task, const LoopOptions& lo) {
  RunPlan plan;
  REQUIRE(plan_policy_run(model, task.model(), lo, &plan).ok());
  return plan;
}

// A task and a PolicyLoop on it, initialised on an arena of exactly the planned bytes. `fill`, when
// not negative, is written over the arena before init (a canary for what the loop really touches).
struct LoopFixture {
  std::unique_ptr<Task> task;
  RunPlan plan;
  Arena64 arena;
  PolicyLoop loop;
  LoopFixture(const PolicyModel& model, const char* task_name, const LoopOptions& lo, int fill = -1)
      : task(make(task_name)), plan(planned(model, *task, lo)), arena(plan.arena_bytes) {
    if (fill >= 0) std::memset(arena.base, fill, plan.arena_bytes);
    REQUIRE(loop.init(model, *task, lo, arena.base, plan.arena_bytes).ok());
  }
  LoopFixture(const LoopFixture&) = delete;
  LoopFixture& operator=(const LoopFixture&) = delete;
};

}  // namespace tdgr::test
