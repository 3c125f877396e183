#pragma once
// The protocol's ceiling (`--replay oracle`, a diagnostic, never a default): instead of generated
// states, replay stored real trajectories of the tasks the generator would replay, through the same
// budget (at least `share` states a task, whole trajectories) and the same labelling (the previous
// learner's actions, not the experts'). What a run loses against this ceiling is what the generator
// loses; what this ceiling loses against multitask is what the learner's schedule and the labelling
// lose.
#include <cstdint>
#include <vector>

#include "trainer/dataset.hpp"
#include "trainer/nn/tensor.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

// Learner inputs (N x 49) of whole real trajectories of each task in `tasks`, drawn from the stages
// before `stage` (the data the run has already met), in an order shuffled from `seed`, cycling if the
// share outgrows them, until each task has at least `share` states. Throws if a task has no
// trajectory in those stages.
nn::Matrix<float> oracle_replay_inputs(const Dataset& ds, const std::vector<Stage>& stages, int stage,
                                       const std::vector<int>& tasks, long long share, std::uint64_t seed);

}  // namespace tdgr
