#pragma once
// The arm's response on the floating hand (issue 20). Meta-World's hand hangs off a 7-joint arm dragged by
// a mocap weld; the floating hand has the weld alone, which gives the arm's average lag and sag but not its
// shape: the arm lags more as it reaches out, differently along each axis, and rests off the mocap
// (+6.2 mm in x and 5.7 mm low after Meta-World's reset, cw10-tasks.md 1.3). This adds, on each of the
// hand's three slides and at every sub-step, the force
//     F_a = k_a (mocap_a - hand_a) - (b_a + c_a max(0, reach - r0)) v_a + f_a        a = x, y, z
// with reach the hand's distance from the arm's shoulder, (0, 0, h) above its base at the origin: an arm
// stretched out and down is the slow one. The numbers come from the scene: a custom numeric "hand_tracking"
// of 14 values (k_x k_y k_z  b_x b_y b_z  c_x c_y c_z  r0  f_x f_y f_z  h). A scene without it gets no
// force, so the hand is the weld's alone, as before.
#include <mujoco/mujoco.h>

#include "tdgr/status.hpp"

namespace tdgr {

struct HandTracking {
  static constexpr int kValues = 14;
  static constexpr const char* kNumericName = "hand_tracking";

  bool enabled = false;
  double stiffness[3] = {0, 0, 0};      // k, N/m toward the mocap
  double damping[3] = {0, 0, 0};        // b, N s/m
  double reach_damping[3] = {0, 0, 0};  // c, N s/m per metre of reach beyond r0
  double reach0 = 0;                    // r0, m
  double bias[3] = {0, 0, 0};           // f, N
  double shoulder_height = 0;           // h, m

  // Reads the scene's numeric (none: disabled); an error names the scene and what was expected.
  Status bind(const mjModel* m, const char* scene_file);
  // Writes the force into qfrc_applied of the hand's three slide dofs (dof0, dof0 + 1, dof0 + 2), from
  // the hand body's position and the mocap's; nothing when disabled.
  void apply(mjData* d, int hand_body, int mocap_id, int dof0) const;
};

}  // namespace tdgr
