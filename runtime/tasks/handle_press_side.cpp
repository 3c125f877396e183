// handle-press-side-v2: press a sideways lever down (cw10-tasks.md §3.6).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class HandlePressSideTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "box", &box_body_);
    if (s) s = find(mjOBJ_SITE, "handleStart", &handle_site_);
    if (s) s = find(mjOBJ_SITE, "goalPress", &goal_site_);
    if (s) s = find_joint("handle", &handle_qpos_, &handle_dof_);
    if (s) {
      const mjtNum* p = model()->site_pos + 3 * goal_site_;
      goal_offset_ = {p[0], p[1], p[2]};
    }
    return s;
  }

  void place(Rng& rng) override {
    const Vec3 b{rng.uniform(-0.35, -0.25), rng.uniform(0.65, 0.75), rng.uniform(-0.001, 0.001)};
    move_fixture(box_body_, b);
    data()->qpos[handle_qpos_] = -0.001;
    data()->qvel[handle_dof_] = 0;
    goal_ = b + goal_offset_;  // the goalPress site, fixed to the housing
  }

  void object_slots(double s[14]) const override {
    const Vec3 h = site_pos(handle_site_);
    s[0] = h[0], s[1] = h[1], s[2] = h[2];
    for (int i = 3; i < 14; ++i) s[i] = 0;  // no quaternion, no second object
  }

  bool evaluate_success() const override { return std::fabs(site_pos(handle_site_)[2] - goal_[2]) <= 0.02; }

  int box_body_ = -1, handle_site_ = -1, goal_site_ = -1, handle_qpos_ = -1, handle_dof_ = -1;
  Vec3 goal_offset_{0, 0, 0};
};

}  // namespace

void handle_press_side_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 target = xy_dist(v.hand, v.obj1) > 0.02 ? v.obj1 + Vec3{0, 0, 0.2} : v.obj1 + Vec3{0, 0, -0.5};
  move_to(v.hand, target, 25.0, 1.0, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(handle_press_side){
    {"handle-press-side", 5, "handle_press_side.xml", kHandMid, kHandLow, kHandHigh, 25},
    make_task<HandlePressSideTask>,
    handle_press_side_expert};

}  // namespace tdgr
