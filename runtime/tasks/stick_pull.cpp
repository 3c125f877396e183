// stick-pull-v2: grasp the stick, hook it through the thermos handle, drag the thermos to the goal
// (cw10-tasks.md §3.5).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class StickPullTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "stick", &stick_body_);
    if (s) s = find_joint("stickjoint", &stick_qpos_, &stick_dof_);
    if (s) s = find(mjOBJ_SITE, "stick_end", &stick_end_);
    if (s) s = find(mjOBJ_SITE, "insertion", &insertion_);
    if (s) s = find_joint("thermos_slidex", &slide_x_qpos_, &slide_x_dof_);
    if (s) s = find_joint("thermos_slidey", &slide_y_qpos_, &slide_y_dof_);
    return s;
  }

  void place(Rng& rng) override {
    // Redraw while stick and goal are closer than 0.1 in the plane.
    Vec3 stick, goal;
    do {
      stick = {rng.uniform(-0.1, 0.0), rng.uniform(0.55, 0.65), rng.uniform(0.0, 0.001)};
      goal = {rng.uniform(0.35, 0.45), rng.uniform(0.45, 0.55), rng.uniform(0.0199, 0.0201)};
    } while (xy_dist(stick, goal) < 0.1);
    place_free_body(stick_qpos_, stick_dof_, {stick[0], stick[1], 0.02});  // on the table, long axis along x
    mjData* d = data();
    // thermos body at (0.2, 0.69, 0): the insertion site at (0.2, 0.6, 0.132)
    d->qpos[slide_x_qpos_] = 0.0;
    d->qpos[slide_y_qpos_] = 0.09;
    d->qvel[slide_x_dof_] = 0;
    d->qvel[slide_y_dof_] = 0;
    goal_ = {goal[0], goal[1], 0.02};
  }

  void object_slots(double s[14]) const override {
    const Vec3 p = body_pos(stick_body_);
    s[0] = p[0], s[1] = p[1], s[2] = p[2];
    mat_to_quat_xyzw(data()->xmat + 9 * stick_body_, s + 3);
    const Vec3 ins = site_pos(insertion_);
    s[7] = ins[0], s[8] = ins[1], s[9] = ins[2];
    for (int i = 10; i < 14; ++i) s[i] = 0;  // the insertion site reports no orientation
  }

  bool evaluate_success() const override {
    const Vec3 end = site_pos(stick_end_), ins = site_pos(insertion_);
    return dist3(ins, goal_) <= 0.12 && end[0] >= ins[0] && std::fabs(end[1] - ins[1]) <= 0.04 &&
           std::fabs(end[2] - ins[2]) <= 0.06;
  }

  int stick_body_ = -1, stick_qpos_ = -1, stick_dof_ = -1, stick_end_ = -1, insertion_ = -1;
  int slide_x_qpos_ = -1, slide_x_dof_ = -1, slide_y_qpos_ = -1, slide_y_dof_ = -1;
};

}  // namespace

void stick_pull_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 s = v.obj1 + Vec3{-0.015, 0, 0.03};  // grasp point on the stick
  const Vec3 t = v.obj2 + Vec3{-0.015, 0, 0.03};  // the same point when the stick is in the loop
  const Vec3 drag = v.goal + Vec3{-0.05, 0, 0};
  Vec3 target;
  if (std::fabs(s[0] - t[0]) > 0.04) {  // not yet through the loop
    if (xy_dist(v.hand, s) > 0.02) {
      target = s + Vec3{0, 0, 0.1};
    } else if (z_dist(v.hand, s) > 0.02) {
      target = s;
    } else if (std::fabs(s[1] - t[1]) > 0.02) {
      target = {s[0], t[1], s[2]};
    } else if (std::fabs(s[2] - t[2]) > 0.02) {
      target = {s[0], t[1], t[2]};
    } else {
      target = t;  // push in +x through the loop
    }
  } else {
    target = drag;
  }
  const double grab = (xy_dist(v.hand, s) > 0.02 || z_dist(v.hand, s) > 0.1) ? -1.0 : 0.7;
  move_to(v.hand, target, 25.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(stick_pull){{"stick-pull", 4, "stick_pull.xml", kHandMid, {-0.5, 0.35, 0.05}, kHandHigh, 25},
                             make_task<StickPullTask>,
                             stick_pull_expert};

}  // namespace tdgr
