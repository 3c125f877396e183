// The arm's response model (tdgr/hand_tracking.hpp): a scene's "hand_tracking" numeric shapes the hand's
// lag by posture and axis and moves its rest, as Meta-World's arm does (issue 20); a scene without it is
// the weld alone (test_hand_dynamics.cpp), and a malformed one is refused with a line naming it.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "runtime/task_test_util.hpp"

using namespace tdgr;

namespace {

// A copy of the scenes whose robot.xml carries `numeric` (the 14 values as text) in place of the shipped
// scenes' own (empty: none, the weld alone), made the models directory for as long as it lives.
class TrackedScenes {
 public:
  explicit TrackedScenes(const std::string& numeric) {
    const char* env = std::getenv("TDGR_MODELS_DIR");
    REQUIRE_MESSAGE(env, "the tests run with TDGR_MODELS_DIR set");
    original_ = env;
    dir_ = std::filesystem::temp_directory_path() /
           ("tdgr_hand_tracking_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(original_, dir_, std::filesystem::copy_options::recursive);
    const std::filesystem::path robot = dir_ / "robot.xml";
    std::stringstream text;
    text << std::ifstream(robot).rdbuf();
    std::string xml = text.str();
    const std::string shipped = "<custom><numeric name=\"hand_tracking\"";
    if (const std::size_t from = xml.find(shipped); from != std::string::npos) {
      const std::size_t to = xml.find("</custom>", from);
      REQUIRE(to != std::string::npos);
      xml.erase(from, to + std::string("</custom>").size() - from);
    }
    const std::string tag = "<mujocoinclude>";
    const std::size_t at = xml.find(tag);
    REQUIRE(at != std::string::npos);
    if (!numeric.empty())
      xml.insert(at + tag.size(),
                 "\n  <custom><numeric name=\"hand_tracking\" data=\"" + numeric + "\"/></custom>");
    std::ofstream(robot) << xml;
    ::setenv("TDGR_MODELS_DIR", dir_.c_str(), 1);
  }
  ~TrackedScenes() {
    ::setenv("TDGR_MODELS_DIR", original_.c_str(), 1);
    std::filesystem::remove_all(dir_);
  }
  TrackedScenes(const TrackedScenes&) = delete;
  TrackedScenes& operator=(const TrackedScenes&) = delete;

 private:
  std::string original_;
  std::filesystem::path dir_;
};

struct Rest {
  double dx, dz;  // hand minus mocap after the reset
};

Rest rest_after_reset(Task& task) {
  task.reset(0);
  const int mocap = task.model()->body_mocapid[test::body_id(task, "mocap")];
  const double* m = task.data()->mocap_pos + 3 * mocap;
  return {task.observation()[0] - m[0], task.observation()[2] - m[2]};
}

// Moves the hand to `target` and lets it settle, then drives it at full speed along `axis` (0 x, 2 z,
// sign `dir`) for 20 steps: the lag of the hand behind the mocap along that axis.
double lag_at(Task& task, const Vec3& target, int axis, double dir) {
  task.reset(0);
  for (int k = 0; k < 120; ++k) {
    double a[4] = {0, 0, 0, -1};
    for (int i = 0; i < 3; ++i) a[i] = std::clamp(30 * (target[i] - task.observation()[i]), -1.0, 1.0);
    task.step(a);
  }
  const int mocap = task.model()->body_mocapid[test::body_id(task, "mocap")];
  const double start = task.data()->mocap_pos[3 * mocap + axis];
  double a[4] = {0, 0, 0, -1};
  a[axis] = dir;
  for (int k = 0; k < 20; ++k) task.step(a);
  const double moved = task.data()->mocap_pos[3 * mocap + axis] - start;
  REQUIRE(std::fabs(moved) > 0.15);  // the mocap really moved (not held at a bound)
  return dir * (task.data()->mocap_pos[3 * mocap + axis] - task.observation()[axis]);
}

}  // namespace

TEST_CASE("hand tracking: the bias moves the hand's rest to Meta-World's (+6.2 mm in x, 5.7 mm low)") {
  {
    // The shipped scenes carry the fitted model with half the z bias (-4.4 N): it rests 4.8 mm low, between
    // the weld's 4.0 and the arm's 5.7, as the full -8.7 N drops shelf-place's expert to 96 % (README).
    auto task = test::make("push");
    const Rest r = rest_after_reset(*task);
    MESSAGE("shipped scenes' rest: x " << r.dx * 1e3 << " mm, z " << r.dz * 1e3 << " mm");
    CHECK(r.dx == doctest::Approx(0.0062).epsilon(0.15));
    CHECK(r.dz < -0.0045);
    CHECK(r.dz > -0.0057);
  }
  {
    TrackedScenes weld_alone("");
    auto plain = test::make("push");
    CHECK(std::fabs(rest_after_reset(*plain).dx) <
          0.001);  // without the model the weld rests on the mocap in x
  }
  TrackedScenes bias_only("0 0 0  0 0 0  0 0 0  0.7  33 0 -8.7  0.32");
  auto task = test::make("push");
  const Rest r = rest_after_reset(*task);
  MESSAGE("bias alone: rest x " << r.dx * 1e3 << " mm, z " << r.dz * 1e3 << " mm");
  CHECK(r.dx == doctest::Approx(0.0062).epsilon(0.15));
  CHECK(r.dz == doctest::Approx(-0.0057).epsilon(0.15));
}

TEST_CASE("hand tracking: the lag grows as the arm stretches out and down, along x and y but not z") {
  // c = 3000 N s/m per metre along x and y beyond a reach of 0.7 from a shoulder 0.32 above the base
  const Vec3 near{0.0, 0.55, 0.25}, far{-0.1, 0.85, 0.08};
  double weld_near = 0, weld_far_z = 0;
  {
    TrackedScenes weld_alone("");
    auto task = test::make("push");  // the weld alone: the same lag everywhere
    weld_near = lag_at(*task, near, 0, +1);
    weld_far_z = lag_at(*task, far, 2, +1);
    CHECK(lag_at(*task, far, 0, +1) == doctest::Approx(weld_near).epsilon(0.1));
  }
  TrackedScenes scenes("0 0 0  0 0 0  3000 3000 0  0.7  0 0 0  0.32");
  auto task = test::make("push");
  const double lag_near = lag_at(*task, near, 0, +1);
  const double lag_far = lag_at(*task, far, 0, +1);
  const double lag_far_z = lag_at(*task, far, 2, +1);
  MESSAGE("lag x near " << lag_near * 1e3 << " mm, far " << lag_far * 1e3 << " mm; z far " << lag_far_z * 1e3
                        << " mm (weld alone " << weld_near * 1e3 << ", z " << weld_far_z * 1e3 << ")");
  CHECK(lag_near == doctest::Approx(weld_near).epsilon(0.05));  // within the reach: the weld's
  // more than 2 cm above the weld's, and under the 10-12 cm the spec measured near the edge of the reach
  CHECK(lag_far > lag_near + 0.02);
  CHECK(lag_far < 0.12);
  CHECK(lag_far_z == doctest::Approx(weld_far_z).epsilon(0.1));  // no reach term on z
}

TEST_CASE("hand tracking: a numeric of the wrong size or a negative gain is refused, naming the scene") {
  {
    TrackedScenes scenes("1 2 3");
    Status s;
    CHECK_FALSE(create_task("push", &s));
    const std::string what = s.what();
    CHECK(what.find("push.xml") != std::string::npos);
    CHECK(what.find("numeric 'hand_tracking': expected 14 values, found 3") != std::string::npos);
  }
  {
    TrackedScenes scenes("0 0 0  -5 0 0  0 0 0  0.7  0 0 0  0.32");
    Status s;
    CHECK_FALSE(create_task("push", &s));
    CHECK(std::string(s.what()).find("value 3 is -5") != std::string::npos);
  }
}
