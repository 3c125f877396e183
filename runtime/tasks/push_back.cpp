// push-back-v2: move the block back toward the robot (cw10-tasks.md §3.4).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class PushBackTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override { return find_free_body("obj", "objGeom", "objjoint", &block_); }

  void place(Rng& rng) override {
    // Redraw while block and goal are closer than 0.15 in the plane.
    Vec3 block, goal;
    do {
      block = {rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.85), 0.02};
      goal = {rng.uniform(-0.1, 0.1), rng.uniform(0.6, 0.7), rng.uniform(0.0199, 0.0201)};
    } while (xy_dist(block, goal) < 0.15);
    // The block keeps the height it settled to during the hand reset (its geom z, about 0.02).
    const double z = geom_pos(block_.geom)[2];
    place_free_body(block_.qpos, block_.dof, {block[0], block[1], z});
    goal_ = {goal[0], goal[1], z};  // the sampled goal z is replaced by the block's height
  }

  void object_slots(double s[14]) const override {
    one_object_slots(geom_pos(block_.geom), s);
    mat_to_quat_xyzw(data()->geom_xmat + 9 * block_.geom, s + 3);
  }

  bool evaluate_success() const override { return dist3(geom_pos(block_.geom), goal_) <= 0.07; }

  FreeBody block_;
};

}  // namespace

void push_back_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3& block = v.obj1;
  Vec3 target;
  if (xy_dist(v.hand, block) > 0.04) {
    target = block + Vec3{0, 0, 0.3};
  } else if (z_dist(v.hand, block) > 0.055) {
    target = block;
  } else {
    target = {v.goal[0], v.goal[1], v.goal[2] + v.hand[2]};
  }
  const double grab = (xy_dist(v.hand, block) > 0.04 || z_dist(v.hand, block) > 0.085) ? 0.0 : 0.9;
  move_to(v.hand, target, 10.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(push_back){{"push-back", 3, "push_back.xml", kHandMid, kHandLow, kHandHigh, 10},
                            make_task<PushBackTask>,
                            push_back_expert};

}  // namespace tdgr
