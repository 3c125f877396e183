// push-v2: push the puck to the goal (cw10-tasks.md §3.7).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class PushTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override { return find_free_body("obj", "objGeom", "objjoint", &puck_); }

  void place(Rng& rng) override {
    // Redraw while puck and goal are closer than 0.15 in the plane.
    Vec3 puck, goal;
    do {
      puck = {rng.uniform(-0.1, 0.1), rng.uniform(0.6, 0.7), 0.02};
      goal = {rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.9), rng.uniform(0.01, 0.02)};
    } while (xy_dist(puck, goal) < 0.15);
    place_free_body(puck_.qpos, puck_.dof, {puck[0], puck[1], 0.02});
    goal_ = {goal[0], goal[1], 0.02};  // the goal takes the puck's height
  }

  void object_slots(double s[14]) const override {
    one_object_slots(body_pos(puck_.body), s);
    mat_to_quat_xyzw(data()->geom_xmat + 9 * puck_.geom, s + 3);
  }

  bool evaluate_success() const override { return dist3(body_pos(puck_.body), goal_) <= 0.05; }

  FreeBody puck_;
};

}  // namespace

void push_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 p = v.obj1 + Vec3{-0.005, 0, 0};
  Vec3 target;
  if (xy_dist(v.hand, p) > 0.02) {
    target = p + Vec3{0, 0, 0.2};
  } else if (z_dist(v.hand, p) > 0.04) {
    target = p + Vec3{0, 0, 0.03};
  } else {
    target = v.goal;
  }
  const double grab = (xy_dist(v.hand, p) > 0.02 || z_dist(v.hand, p) > 0.1) ? 0.0 : 0.6;
  move_to(v.hand, target, 10.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(push){
    {"push", 6, "push.xml", kHandMid, kHandLow, kHandHigh, 10}, make_task<PushTask>, push_expert};

}  // namespace tdgr
