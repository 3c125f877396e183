// Issue 20's goal on the shipped scenes at full size: 100 demonstrations a task, episode lengths and
// manipulation phases within ±5 % of the reference, held grips within ±0.02, the three known shortfalls
// within 2 points of their adopted drift. (tests/trainer/test_scene_calibration.cpp: the quick version the
// default suite runs.)
#include "trainer/scene_calibration.hpp"

TEST_CASE("scene calibration: 100 demonstrations a task against the reference data and the original scenes") {
  tdgr::test::check_scene_calibration({100, 0.05, 0.05, 0.02}, 0.02);
}
