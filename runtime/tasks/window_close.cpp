// window-close-v2: slide the window pane shut in -x (cw10-tasks.md §3.9).
#include "runtime/tasks/tasks.hpp"

namespace tdgr {

namespace {

class WindowCloseTask final : public Task {
 public:
  using Task::Task;

 private:
  Status bind() override {
    Status s = find(mjOBJ_BODY, "window", &frame_body_);
    if (s) s = find(mjOBJ_SITE, "handleCloseStart", &handle_site_);
    if (s) s = find_joint("window_slide", &slide_qpos_, &slide_dof_);
    return s;
  }

  void place(Rng& rng) override {
    const Vec3 w{0.0, rng.uniform(0.75, 0.9), 0.2};
    move_fixture(frame_body_, w);
    data()->qpos[slide_qpos_] = 0.2;  // open
    data()->qvel[slide_dof_] = 0;
    goal_ = w;
  }

  void object_slots(double s[14]) const override {
    const Vec3 h = site_pos(handle_site_);
    s[0] = h[0], s[1] = h[1], s[2] = h[2];
    for (int i = 3; i < 14; ++i) s[i] = 0;  // no quaternion, no second object
  }

  bool evaluate_success() const override { return std::fabs(site_pos(handle_site_)[0] - goal_[0]) <= 0.05; }

  int frame_body_ = -1, handle_site_ = -1, slide_qpos_ = -1, slide_dof_ = -1;
};

}  // namespace

void window_close_expert(const double obs[kObsDim], double a[kActionDim]) {
  const ExpertView v(obs);
  const Vec3 q = v.obj1 + Vec3{0.03, -0.03, -0.08};
  Vec3 target;
  if (xy_dist(v.hand, q) > 0.04) {
    target = q + Vec3{0, 0, 0.25};
  } else if (z_dist(v.hand, q) > 0.02) {
    target = q;
  } else {
    target = q + Vec3{-0.1, 0, 0};
  }
  move_to(v.hand, target, 25.0, 1.0, a);
}

// name, CW10 index, scene (models/), hand start, mocap box (cw10-tasks.md §3), the expert's gain
TDGR_DEFINE_TASK(window_close){{"window-close", 8, "window_close.xml", kHandNear, kHandLow, kHandHigh, 25},
                               make_task<WindowCloseTask>,
                               window_close_expert};

}  // namespace tdgr
