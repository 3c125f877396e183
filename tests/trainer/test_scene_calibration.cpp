// Issue 20's goal on the shipped scenes, quick: 20 demonstrations a task (about 4 s), so the tolerances are
// wider than the goal's ±5 % / ±0.02 (tests/slow/test_scene_calibration.cpp holds those at 100), yet far
// inside the drift the scenes had before (manipulation phases 11-33 % short, grips 0.03-0.06 wide).
#include "trainer/scene_calibration.hpp"

TEST_CASE(
    "scene calibration: 20 demonstrations a task keep the lengths, phases and grips near the reference") {
  tdgr::test::check_scene_calibration({20, 0.08, 0.08, 0.025}, 0.04);
}
