// peg-unplug-side-v2: pull the plug sideways out of the wall socket (cw10-tasks.md §3.10).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class PegUnplugSideTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "box", &wall_body_);
    if (s) s = find(mjOBJ_BODY, "plug1", &plug_body_);
    if (s) s = find(mjOBJ_SITE, "pegEnd", &end_site_);
    if (s) s = find_joint("plug1_joint", &plug_qpos_, &plug_dof_);
    return s;
  }

  void place(Rng& rng) override {
    const Vec3 b{rng.uniform(-0.25, -0.15), rng.uniform(0.6, 0.8), rng.uniform(-0.001, 0.001)};
    move_fixture(wall_body_, b);
    const Vec3 plug = b + Vec3{0.044, 0, 0.131};
    // Meta-World zeroes only the linear velocity; the plug fell freely without turning during the
    // hand reset (see the scene), so its angular velocity is zero as well.
    place_free_body(plug_qpos_, plug_dof_, plug);
    goal_ = plug + Vec3{0.15, 0, 0};
  }

  void object_slots(double s[14]) const override {
    one_object_slots(site_pos(end_site_), s);
    body_quat_wxyz(plug_body_, s + 3);
  }

  bool evaluate_success() const override { return dist3(site_pos(end_site_), goal_) <= 0.07; }

  int wall_body_ = -1, plug_body_ = -1, end_site_ = -1, plug_qpos_ = -1, plug_dof_ = -1;
};

}  // namespace

void peg_unplug_side_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 e = v.obj1 + Vec3{-0.02, 0, 0.035};
  Vec3 target;
  if (xy_dist(v.hand, e) > 0.04) {
    target = e + Vec3{0, 0, 0.2};
  } else if (std::fabs(v.hand[2] - 0.15) > 0.02) {
    target = {e[0], e[1], 0.15};
  } else {
    target = v.hand + Vec3{0.01, 0, 0};
  }
  const double grab = (xy_dist(v.hand, e) > 0.04 || z_dist(v.hand, e) > 0.15) ? -1.0 : 0.1;
  move_to(v.hand, target, 25.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(peg_unplug_side){
    {"peg-unplug-side", 9, "peg_unplug_side.xml", kHandMid, kHandLow, kHandHigh, 25},
    make_task<PegUnplugSideTask>,
    peg_unplug_side_expert};

}  // namespace tdgr
