// The floating hand must follow the mocap as Meta-World's arm-dragged hand does (cw10-tasks.md §1.2):
// sag ~4 mm, 0.6 / 2.8 / 6.8 / 12.5 mm after 1..4 full-speed steps, a steady lag of 3.4-5.7 cm.
#include <cstdio>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

namespace {
struct Response {
  double sag;        // mocap z - hand z at rest after reset
  double moved[10];  // hand x displacement after k+1 steps of a = (+1, 0, 0, 0)
  double lag;        // mocap x - hand x after 20 full-speed steps
};

Response measure(Task& task) {
  task.reset(0);
  Response r{};
  const int mocap = task.model()->body_mocapid[test::body_id(task, "mocap")];
  const Vec3 start = test::obs3(task, 0);
  r.sag = task.data()->mocap_pos[3 * mocap + 2] - start[2];
  const double a[4] = {1, 0, 0, -1};
  for (int k = 0; k < 20; ++k) {
    task.step(a);
    if (k < 10) r.moved[k] = task.observation()[0] - start[0];
  }
  r.lag = task.data()->mocap_pos[3 * mocap + 0] - task.observation()[0];
  return r;
}
}  // namespace

TEST_CASE("hand dynamics: sag, first steps and steady lag match the arm within the stated tolerance") {
  auto task = test::make("push");  // any scene: the hand starts clear of every object
  const Response r = measure(*task);
  MESSAGE("sag " << r.sag * 1e3 << " mm; steps 1-4: " << r.moved[0] * 1e3 << " " << r.moved[1] * 1e3 << " "
                 << r.moved[2] * 1e3 << " " << r.moved[3] * 1e3 << " mm; lag " << r.lag * 1e3 << " mm");
  // Tolerance: +-1 mm on the sag, +-1 mm or +-25% (whichever is larger) on steps 1-4, lag in the arm's
  // measured band widened by 5 mm on each side.
  CHECK(r.sag == doctest::Approx(0.004).epsilon(0.25));
  const double arm[4] = {0.0006, 0.0028, 0.0068, 0.0125};
  for (int k = 0; k < 4; ++k) {
    const double tol = std::max(0.001, 0.25 * arm[k]);
    CHECK(std::fabs(r.moved[k] - arm[k]) <= tol);
  }
  CHECK(r.lag >= 0.034 - 0.005);
  CHECK(r.lag <= 0.057 + 0.005);
}
