#include "tdgr/hand_tracking.hpp"

#include <algorithm>
#include <cmath>

namespace tdgr {

Status HandTracking::bind(const mjModel* m, const char* scene_file) {
  *this = HandTracking{};
  const int id = mj_name2id(m, mjOBJ_NUMERIC, kNumericName);
  if (id < 0) return Status{};
  if (m->numeric_size[id] != kValues) {
    return Status::error(StatusCode::invalid_model, "%s: numeric '%s': expected %d values, found %d",
                         scene_file, kNumericName, kValues, m->numeric_size[id]);
  }
  const mjtNum* v = m->numeric_data + m->numeric_adr[id];
  for (int i = 0; i < kValues; ++i) {
    if (!std::isfinite(v[i]) || (i < 10 && v[i] < 0)) {
      return Status::error(
          StatusCode::invalid_model,
          "%s: numeric '%s': value %d is %g, expected a finite number (>= 0 for the first 10)", scene_file,
          kNumericName, i, static_cast<double>(v[i]));
    }
  }
  for (int a = 0; a < 3; ++a) {
    stiffness[a] = v[a];
    damping[a] = v[3 + a];
    reach_damping[a] = v[6 + a];
    bias[a] = v[10 + a];
  }
  reach0 = v[9];
  shoulder_height = v[13];
  enabled = true;
  return Status{};
}

void HandTracking::apply(mjData* d, int hand_body, int mocap_id, int dof0) const {
  if (!enabled) return;
  const mjtNum* hand = d->xpos + 3 * hand_body;
  const mjtNum* target = d->mocap_pos + 3 * mocap_id;
  const double up = hand[2] - shoulder_height;
  const double reach = std::sqrt(hand[0] * hand[0] + hand[1] * hand[1] + up * up);
  const double beyond = std::max(0.0, reach - reach0);
  for (int a = 0; a < 3; ++a) {
    const double v = d->qvel[dof0 + a];
    d->qfrc_applied[dof0 + a] =
        stiffness[a] * (target[a] - hand[a]) - (damping[a] + reach_damping[a] * beyond) * v + bias[a];
  }
}

}  // namespace tdgr
