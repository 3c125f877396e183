// push-back-v2: move the block back toward the robot (cw10-tasks.md §3.4).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class PushBackTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "obj", &block_body_);
    if (s) s = find(mjOBJ_GEOM, "objGeom", &block_geom_);
    if (s) s = find_joint("objjoint", &block_qpos_, &block_dof_);
    return s;
  }

  void place(Rng& rng) override {
    // Redraw while block and goal are closer than 0.15 in the plane.
    Vec3 block, goal;
    do {
      block = {rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.85), 0.02};
      goal = {rng.uniform(-0.1, 0.1), rng.uniform(0.6, 0.7), rng.uniform(0.0199, 0.0201)};
    } while (xy_dist(block, goal) < 0.15);
    // The block keeps the height it settled to during the hand reset (its geom z, about 0.02).
    const double z = geom_pos(block_geom_)[2];
    mjtNum* q = data()->qpos + block_qpos_;
    q[0] = block[0];
    q[1] = block[1];
    q[2] = z;
    q[3] = 1, q[4] = q[5] = q[6] = 0;
    for (int i = 0; i < 6; ++i) data()->qvel[block_dof_ + i] = 0;
    goal_ = {goal[0], goal[1], z};  // the sampled goal z is replaced by the block's height
  }

  void object_slots(double s[14]) const override {
    const Vec3 p = geom_pos(block_geom_);
    s[0] = p[0], s[1] = p[1], s[2] = p[2];
    mat_to_quat_xyzw(data()->geom_xmat + 9 * block_geom_, s + 3);
    for (int i = 7; i < 14; ++i) s[i] = 0;
  }

  bool evaluate_success() const override { return dist3(geom_pos(block_geom_), goal_) <= 0.07; }

  int block_body_ = -1, block_geom_ = -1, block_qpos_ = -1, block_dof_ = -1;
};

}  // namespace

std::unique_ptr<Task> create_push_back(const TaskInfo& info, Status* status) {
  return make_task<PushBackTask>(info, status);
}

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
TDGR_DEFINE_TASK(push_back){
    {"push-back", 3, "push_back.xml", kHandMid, kHandLow, kHandHigh, 10}, create_push_back, push_back_expert};

}  // namespace tdgr
