#pragma once
// Issue 20's goal for the shipped scenes, as a check: the experts' demonstrations against the reference
// figures of trainer/expert_reference.hpp. Episode length within a tolerance of the t-DGR data's (the
// reference data, cw10-tasks.md §4), the manipulation phase after the grasp and the held grip within one of
// Meta-World's original scenes where they were measured. The three figures the scenes do not bring inside
// the goal (README, "Calibrating contact and tracking") are held instead to the band they were adopted at,
// so they cannot drift further unseen either.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "trainer/collect.hpp"
#include "trainer/expert_phases.hpp"
#include "trainer/expert_reference.hpp"

namespace tdgr::test {

struct CalibrationTolerance {
  int per_task;   // demonstrations collected a task (seed 1)
  double length;  // relative, of the t-DGR data's mean length
  double phase;   // relative, of the original's phase
  double grip;    // absolute, of the original's held grip
};

// Relative drift of a figure outside the goal, as adopted (100 demonstrations: faucet-close -9.3 %,
// handle-press-side +6.4 %, push's phase +6.6 %); checked to stay within `band` of it.
struct KnownShortfall {
  const char* task;
  bool phase;  // false: the episode length
  double adopted;
};
inline constexpr KnownShortfall kKnownShortfalls[] = {
    {"faucet-close", false, -0.093}, {"handle-press-side", false, +0.064}, {"push", true, +0.066}};

inline const KnownShortfall* known_shortfall(const std::string& task, bool phase) {
  for (const auto& k : kKnownShortfalls)
    if (task == k.task && phase == k.phase) return &k;
  return nullptr;
}

// Collects the demonstrations and checks every task's figures; `band` is how far a known shortfall may
// move from its adopted drift.
inline void check_scene_calibration(const CalibrationTolerance& tol, double band) {
  CollectOptions co;
  co.per_task = tol.per_task;
  const Dataset ds = collect_demonstrations(co, nullptr);
  const std::vector<TaskPhases> phases = task_phases(ds);
  REQUIRE(phases.size() == 10);
  for (const TaskPhases& p : phases) {
    CAPTURE(p.task);
    const ExpertReference* ref = find_expert_reference(p.task);
    REQUIRE(ref);
    const auto check_drift = [&](double ours, double reference, bool phase, double tolerance) {
      const double drift = ours / reference - 1;
      CAPTURE(ours);
      CAPTURE(reference);
      CAPTURE(phase);
      const KnownShortfall* k = known_shortfall(p.task, phase);
      // a known shortfall may also come inside the goal (a small sample can put it there)
      CHECK((std::fabs(drift) <= tolerance || (k && std::fabs(drift - k->adopted) <= band)));
    };
    check_drift(p.mean_length, ref->tdgr_mean_length, false, tol.length);
    if (ref->original_phase_steps > 0)
      check_drift(p.mean_phase_steps, ref->original_phase_steps, true, tol.phase);
    if (ref->original_held_grip > 0) {
      CAPTURE(p.mean_held_grip);
      CHECK(std::fabs(p.mean_held_grip - ref->original_held_grip) <= tol.grip);
    }
  }
}

}  // namespace tdgr::test
