// faucet-close-v2: rotate the faucet handle to the closed side (cw10-tasks.md §3.3).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class FaucetCloseTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "faucetBase", &base_body_);
    if (s) s = find(mjOBJ_SITE, "handleStartClose", &tip_site_);
    if (s) s = find_joint("knob_Joint_1", &knob_qpos_, &knob_dof_);
    return s;
  }

  void place(Rng& rng) override {
    const Vec3 b{rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.85), 0.0};
    move_fixture(base_body_, b);
    // The simulator reset already put the hinge at 0; keep it explicit.
    data()->qpos[knob_qpos_] = 0;
    data()->qvel[knob_dof_] = 0;
    goal_ = b + Vec3{-0.175, 0, 0.125};
  }

  Vec3 tip() const { return site_pos(tip_site_) + Vec3{0, 0, -0.01}; }

  void object_slots(double s[14]) const override {
    one_object_slots(tip(), s);
    body_quat_wxyz(base_body_, s + 3);  // static base: stays (1, 0, 0, 0)
  }

  bool evaluate_success() const override { return dist3(tip(), goal_) <= 0.07; }

  int base_body_ = -1, tip_site_ = -1, knob_qpos_ = -1, knob_dof_ = -1;
};

}  // namespace

void faucet_close_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 f = v.obj1 + Vec3{0.04, 0, 0.03};
  Vec3 target;
  if (xy_dist(v.hand, f) > 0.04) {
    target = f + Vec3{0, 0, 0.1};
  } else if (z_dist(v.hand, f) > 0.04) {
    target = f;
  } else {
    target = f + Vec3{-0.1, 0.05, 0};
  }
  move_to(v.hand, target, 25.0, 1.0, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(faucet_close){
    {"faucet-close", 2, "faucet_close.xml", kHandNear, {-0.5, 0.40, -0.15}, kHandHigh, 25},
    make_task<FaucetCloseTask>,
    faucet_close_expert};

}  // namespace tdgr
