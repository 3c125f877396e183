// shelf-place-v2: pick up the block and place it on the shelf's upper board (cw10-tasks.md §3.8).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

constexpr double kGoalAboveShelf = 0.3;  // goal site = shelf origin + (0, 0, 0.3)

class ShelfPlaceTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find_free_body("obj", nullptr, "objjoint", &block_);
    if (s) s = find(mjOBJ_BODY, "shelf", &shelf_body_);
    if (s && model()->body_dofnum[shelf_body_] != 0) {
      s = Status::error(StatusCode::invalid_model, "%s: body 'shelf' must be static", info().scene_file);
    }
    return s;
  }

  void place(Rng& rng) override {
    // Redraw while block and goal are closer than 0.1 in the plane.
    Vec3 block, goal;
    do {
      block = {rng.uniform(-0.1, 0.1), rng.uniform(0.5, 0.6), rng.uniform(0.019, 0.021)};
      goal = {rng.uniform(-0.1, 0.1), rng.uniform(0.8, 0.9), rng.uniform(0.299, 0.301)};
    } while (xy_dist(block, goal) < 0.1);
    move_fixture(shelf_body_, goal - Vec3{0, 0, kGoalAboveShelf});
    goal_ = goal;                                                          // = shelf origin + (0, 0, 0.3)
    place_free_body(block_.qpos, block_.dof, {block[0], block[1], 0.02});  // on the table (not the sampled z)
  }

  void object_slots(double s[14]) const override {
    one_object_slots(body_pos(block_.body), s);
    mat_to_quat_xyzw(data()->xmat + 9 * block_.body, s + 3);
  }

  bool evaluate_success() const override { return dist3(body_pos(block_.body), goal_) <= 0.07; }

  FreeBody block_;
  int shelf_body_ = -1;
};

}  // namespace

void shelf_place_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 k = v.obj1 + Vec3{-0.005, 0, 0.015};  // grasp point
  const double shelf_x = v.goal[0];
  Vec3 target;
  if (xy_dist(v.hand, k) > 0.04) {
    target = k + Vec3{0, 0, 0.3};
  } else if (z_dist(v.hand, k) > 0.04) {
    target = k;
  } else if (std::fabs(v.hand[0] - shelf_x) > 0.02) {
    target = {shelf_x, v.hand[1], 0.3};
  } else if (v.hand[2] < 0.30) {
    target = v.hand + Vec3{0, 0, 0.3};  // lift
  } else {
    target = v.hand + Vec3{0, 0.05, 0};  // into the shelf
  }
  const double grab = (xy_dist(v.hand, v.obj1) > 0.04 || z_dist(v.hand, v.obj1) > 0.15) ? -1.0 : 0.7;
  move_to(v.hand, target, 25.0, grab, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(shelf_place){{"shelf-place", 7, "shelf_place.xml", kHandMid, kHandLow, kHandHigh, 25},
                              make_task<ShelfPlaceTask>,
                              shelf_place_expert};

}  // namespace tdgr
