#pragma once
// Per-task statistics of a dataset's demonstrations that show where the re-created tasks drift from
// Meta-World's (issue 20): episode length, the manipulation phase after the grasp, and the grip reading
// while the object is held.
//  - the grasp: the first step whose action closes the gripper (action[3] > 0; the experts open with -1
//    until they grasp). A demonstration whose expert never closes, or closes from the first step (the
//    pressing tasks: faucet, handle, window), has no grasp.
//  - the manipulation phase: the steps from the grasp to the end of the demonstration.
//  - the held grip reading: observation 3 (the fingers' opening) averaged over the phase from
//    kGripSettleSteps after the grasp, when the fingers have closed on the object.
#include <string>
#include <vector>

#include "trainer/dataset.hpp"

namespace tdgr {

inline constexpr int kGripSettleSteps = 10;

struct TaskPhases {
  std::string task;
  int demonstrations = 0;
  double mean_length = 0;
  int grasped = 0;               // demonstrations with a grasp
  double mean_phase_steps = -1;  // over those; -1: none
  double mean_held_grip = -1;    // over those with steps past the settling; -1: none
};

// One row per task of the dataset, in its task order.
std::vector<TaskPhases> task_phases(const Dataset& ds);

}  // namespace tdgr
