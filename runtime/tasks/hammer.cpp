// hammer-v2: drive the nail into the block with the hammer (cw10-tasks.md §3.1).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

constexpr Vec3 kGoal{0.24, 0.74, 0.11};  // constant goal site
constexpr double kSuccessDepth = 0.09;   // nail joint position that counts as driven in

class HammerTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "hammer", &hammer_body_);
    if (s) s = find_joint("hammer_joint", &hammer_qpos_, &hammer_dof_);
    if (s) s = find(mjOBJ_BODY, "nail_link", &nail_body_);
    if (s) s = find_joint("NailSlideJoint", &nail_qpos_, nullptr);
    return s;
  }

  void place(Rng& rng) override {
    // Only the position is written (handle centre at table height); the orientation stays what the
    // hammer settled to during the hand reset, and it pops up out of the table on the first steps.
    mjtNum* q = data()->qpos + hammer_qpos_;
    q[0] = rng.uniform(-0.1, 0.1);
    q[1] = rng.uniform(0.4, 0.5);
    q[2] = 0.0;
    for (int i = 0; i < 6; ++i) data()->qvel[hammer_dof_ + i] = 0;
    goal_ = kGoal;
  }

  void object_slots(double s[14]) const override {
    const Vec3 h = body_pos(hammer_body_);
    s[0] = h[0], s[1] = h[1], s[2] = h[2];
    body_quat_wxyz(hammer_body_, s + 3);
    const Vec3 n = body_pos(nail_body_);
    s[7] = n[0], s[8] = n[1], s[9] = n[2];
    s[10] = 1, s[11] = s[12] = s[13] = 0;
  }

  bool evaluate_success() const override { return data()->qpos[nail_qpos_] > kSuccessDepth; }

  int hammer_body_ = -1, hammer_qpos_ = -1, hammer_dof_ = -1, nail_body_ = -1, nail_qpos_ = -1;
};

}  // namespace

void hammer_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 grasp = v.obj1 + Vec3{-0.04, 0, -0.01};
  const Vec3 strike{0.24 - 0.19, 0.71, 0.11 + 0.05};  // hard-coded, not read from the observation
  Vec3 target;
  if (xy_dist(v.hand, grasp) > 0.04) {
    target = grasp + Vec3{0, 0, 0.1};
  } else if (z_dist(v.hand, grasp) > 0.05 && grasp[2] < 0.03) {
    target = grasp + Vec3{0, 0, 0.03};
  } else if (std::hypot(v.hand[0] - strike[0], v.hand[2] - strike[2]) > 0.02) {
    target = {strike[0], v.hand[1], strike[2]};
  } else {
    target = strike;
  }
  const double grab = (xy_dist(v.hand, grasp) > 0.04 || z_dist(v.hand, grasp) > 0.1) ? 0.0 : 0.8;
  move_to(v.hand, target, 10.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(hammer){
    {"hammer", 0, "hammer.xml", kHandNear, kHandLow, kHandHigh, 10}, make_task<HammerTask>, hammer_expert};

}  // namespace tdgr
