#pragma once
// The continual-learning streams: which demonstrations each stage trains on.
//  cw10: ten stages, one task each, in CW10 order.
//  cw20: the ten twice; the second pass reuses the same demonstrations and one-hots.
//  bb10: ten buckets with blurry boundaries (tdgr-reference.md §7): demonstrations 0-32% of task k go
//        to bucket k-1, 33-65% to bucket k, 66-99% to bucket k+1; the end tasks split 50/50 over their
//        two buckets. Models are conditioned on the underlying task, never on the bucket.
//  multitask: one stage with every demonstration.
#include <string>
#include <vector>

#include "trainer/choices.hpp"
#include "trainer/dataset.hpp"

namespace tdgr {

struct Stage {
  std::string name;               // task name (cw10/cw20), "bucket-K" (bb10) or "all-tasks"
  std::vector<int> trajectories;  // indices into Dataset::trajectories
  int own_task = -1;              // CW10 index of the stage's task; -1 for buckets and multitask
  int pass = 0;                   // 0 or 1 (cw20)
};

// CW10 index (registry order) of every trajectory's task; throws if a task is unknown.
std::vector<int> trajectory_task_indices(const Dataset& ds);

// Throws std::runtime_error for a dataset that lacks a CW10 task.
std::vector<Stage> make_stream(Benchmark benchmark, const Dataset& ds);
std::vector<Stage> make_multitask_stream(const Dataset& ds);

}  // namespace tdgr
