// push-wall-v2: push the puck around a wall to a goal behind it (cw10-tasks.md §3.2).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class PushWallTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override { return find_free_body("obj", "objGeom", "objjoint", &puck_); }

  void place(Rng& rng) override {
    // Redraw while puck and goal are closer than 0.15 in the plane.
    Vec3 puck, goal;
    do {
      puck = {rng.uniform(-0.05, 0.05), rng.uniform(0.6, 0.65), 0.015};
      goal = {rng.uniform(-0.05, 0.05), rng.uniform(0.85, 0.9), rng.uniform(0.01, 0.02)};
    } while (xy_dist(puck, goal) < 0.15);
    // The sampled puck z is not used: the puck keeps its current geom height (about 0.02).
    const double z = geom_pos(puck_.geom)[2];
    place_free_body(puck_.qpos, puck_.dof, {puck[0], puck[1], z});
    goal_ = {goal[0], goal[1], z};  // the sampled goal z is discarded for the puck's
  }

  void object_slots(double s[14]) const override {
    one_object_slots(geom_pos(puck_.geom), s);
    mat_to_quat_xyzw(data()->geom_xmat + 9 * puck_.geom, s + 3);
  }

  bool evaluate_success() const override { return dist3(geom_pos(puck_.geom), goal_) <= 0.07; }

  FreeBody puck_;
};

bool in_closed(double v, double lo, double hi) { return v >= lo && v <= hi; }
bool in_open(double v, double lo, double hi) { return v > lo && v < hi; }

}  // namespace

void push_wall_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 p = v.obj1 + Vec3{-0.005, 0, 0};
  Vec3 target;
  if (xy_dist(v.hand, p) > 0.02) {
    target = p + Vec3{0, 0, 0.2};
  } else if (z_dist(v.hand, p) > 0.04) {
    target = p + Vec3{0, 0, 0.03};
  } else if (in_closed(p[0], -0.1, 0.3) && in_closed(p[1], 0.65, 0.75)) {
    target = v.hand + Vec3{-1, 0, 0};  // full speed -x to get around the wall
  } else if ((in_open(p[0], -0.15, 0.05) || in_open(p[0], 0.15, 0.35)) && in_closed(p[1], 0.695, 0.755)) {
    target = v.hand + Vec3{0, 1, 0};  // full speed +y past the wall
  } else {
    target = v.goal;
  }
  const double grab = (xy_dist(v.hand, v.obj1) > 0.02 || z_dist(v.hand, v.obj1) > 0.1) ? 0.0 : 0.6;
  move_to(v.hand, target, 10.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(push_wall){{"push-wall", 1, "push_wall.xml", kHandMid, kHandLow, kHandHigh, 10},
                            make_task<PushWallTask>,
                            push_wall_expert};

}  // namespace tdgr
