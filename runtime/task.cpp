#include "tdgr/task.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tdgr {

namespace {
// Meta-World writes the mocap quaternion (1, 0, 1, 0) every step; MuJoCo normalises it.
constexpr double kDownQuat[4] = {0.7071067811865476, 0.0, 0.7071067811865476, 0.0};
constexpr double kGripperNorm = 0.1;  // fingertip distance that reads as 1.0
}  // namespace

const char* fault_name(std::uint32_t bit) {
  switch (bit) {
    case kFaultNonFiniteAction:
      return "non-finite action";
    case kFaultBadQacc:
      return "MuJoCo bad acceleration (BADQACC)";
    case kFaultContactFull:
      return "MuJoCo contact buffer full";
    case kFaultConstraintFull:
      return "MuJoCo constraint buffer full";
    case kFaultBadState:
      return "MuJoCo bad state or other warning";
    case kFaultFrozen:
      return "episode frozen by an earlier fault";
    default:
      return "unknown fault";
  }
}

Task::Task(const TaskInfo& info, std::unique_ptr<Scene> scene) : info_(info), scene_(std::move(scene)) {}

Status Task::find(mjtObj type, const char* name, int* id) const {
  *id = mj_name2id(model(), type, name);
  if (*id < 0) {
    return Status::error(StatusCode::invalid_model, "%s: scene %s has no %s named '%s'", info_.name,
                         info_.scene_file, mju_type2Str(type), name);
  }
  return Status::success();
}

Status Task::find_joint(const char* name, int* qpos_adr, int* dof_adr) const {
  int id = -1;
  Status s = find(mjOBJ_JOINT, name, &id);
  if (!s) return s;
  if (qpos_adr) *qpos_adr = model()->jnt_qposadr[id];
  if (dof_adr) *dof_adr = model()->jnt_dofadr[id];
  return s;
}

Status Task::find_free_body(const char* body, const char* geom_or_null, const char* joint,
                            FreeBody* out) const {
  Status s = find(mjOBJ_BODY, body, &out->body);
  if (s && geom_or_null) s = find(mjOBJ_GEOM, geom_or_null, &out->geom);
  if (s) s = find_joint(joint, &out->qpos, &out->dof);
  return s;
}

void Task::place_free_body(int qpos_adr, int dof_adr, const Vec3& pos) {
  mjtNum* q = data()->qpos + qpos_adr;
  q[0] = pos[0], q[1] = pos[1], q[2] = pos[2];
  q[3] = 1, q[4] = q[5] = q[6] = 0;
  for (int i = 0; i < 6; ++i) data()->qvel[dof_adr + i] = 0;
}

void Task::one_object_slots(const Vec3& p, double s[14]) {
  s[0] = p[0], s[1] = p[1], s[2] = p[2];
  for (int i = 7; i < 14; ++i) s[i] = 0;
}

Status bind_task(Task& task) {
  const mjModel* m = task.model();
  Status s = task.find(mjOBJ_BODY, "hand", &task.hand_body_);
  if (s) s = task.find_joint("hand_x", &task.hand_qpos_, &task.hand_dof_);
  int qy = -1, qz = -1;
  if (s) s = task.find_joint("hand_y", &qy, nullptr);
  if (s) s = task.find_joint("hand_z", &qz, nullptr);
  if (s && (qy != task.hand_qpos_ + 1 || qz != task.hand_qpos_ + 2)) {
    s = Status::error(StatusCode::invalid_model, "%s: hand_x, hand_y, hand_z must be consecutive joints",
                      task.info_.scene_file);
  }
  int mocap_body = -1;
  if (s) s = task.find(mjOBJ_BODY, "mocap", &mocap_body);
  if (s) {
    task.mocap_id_ = m->body_mocapid[mocap_body];
    if (task.mocap_id_ < 0)
      s = Status::error(StatusCode::invalid_model, "%s: body 'mocap' is not a mocap body",
                        task.info_.scene_file);
  }
  if (s) s = task.tracking_.bind(m, task.info_.scene_file);
  if (s) s = task.find(mjOBJ_SITE, "rightEndEffector", &task.right_tip_);
  if (s) s = task.find(mjOBJ_SITE, "leftEndEffector", &task.left_tip_);
  if (s && m->nu < 2)
    s = Status::error(StatusCode::invalid_model, "%s: expected two gripper actuators", task.info_.scene_file);
  if (s) s = task.bind();
  if (s) {  // Meta-World's construction-time previous frame: the scene's defaults
    mj_forward(m, task.data());
    task.write_frame(task.construction_frame_.data());
  }
  return s;
}

const char* reset_obs_name(ResetObs mode) { return mode == ResetObs::metaworld ? "metaworld" : "fresh"; }

bool parse_reset_obs(const char* name, ResetObs* out) {
  if (std::strcmp(name, "fresh") == 0) {
    *out = ResetObs::fresh;
  } else if (std::strcmp(name, "metaworld") == 0) {
    *out = ResetObs::metaworld;
  } else {
    return false;
  }
  return true;
}

Vec3 Task::body_pos(int body) const {
  const mjtNum* p = data()->xpos + 3 * body;
  return {p[0], p[1], p[2]};
}
Vec3 Task::site_pos(int site) const {
  const mjtNum* p = data()->site_xpos + 3 * site;
  return {p[0], p[1], p[2]};
}
Vec3 Task::geom_pos(int geom) const {
  const mjtNum* p = data()->geom_xpos + 3 * geom;
  return {p[0], p[1], p[2]};
}
void Task::body_quat_wxyz(int body, double q[4]) const {
  for (int i = 0; i < 4; ++i) q[i] = data()->xquat[4 * body + i];
}

void Task::mat_to_quat_xyzw(const mjtNum* m, double q[4]) {
  // scipy's Rotation.from_matrix: pick the largest of the diagonal and the trace (Shepperd's method).
  const double decision[4] = {m[0], m[4], m[8], m[0] + m[4] + m[8]};
  int choice = 0;
  for (int i = 1; i < 4; ++i)
    if (decision[i] > decision[choice]) choice = i;
  auto at = [m](int r, int c) { return m[3 * r + c]; };
  if (choice != 3) {
    const int i = choice, j = (i + 1) % 3, k = (j + 1) % 3;
    q[i] = 1 - decision[3] + 2 * at(i, i);
    q[j] = at(j, i) + at(i, j);
    q[k] = at(k, i) + at(i, k);
    q[3] = at(k, j) - at(j, k);
  } else {
    q[0] = at(2, 1) - at(1, 2);
    q[1] = at(0, 2) - at(2, 0);
    q[2] = at(1, 0) - at(0, 1);
    q[3] = 1 + decision[3];
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

std::uint32_t Task::read_warnings() {
  std::uint32_t faults = 0;
  const mjData* d = data();
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == warnings_seen_[i]) continue;
    warnings_seen_[i] = d->warning[i].number;
    switch (i) {
      case mjWARN_BADQACC:
        faults |= kFaultBadQacc;
        break;
      case mjWARN_CONTACTFULL:
        faults |= kFaultContactFull;
        break;
      case mjWARN_CNSTRFULL:
        faults |= kFaultConstraintFull;
        break;
      case mjWARN_VGEOMFULL:
        break;  // rendering only
      default:
        faults |= kFaultBadState;
        break;
    }
  }
  return faults;
}

void Task::settle_hand() {
  mjData* d = data();
  for (int it = 0; it < kHandResetIterations; ++it) {
    for (int i = 0; i < 3; ++i) d->mocap_pos[3 * mocap_id_ + i] = info_.hand_init[i];
    for (int i = 0; i < 4; ++i) d->mocap_quat[4 * mocap_id_ + i] = kDownQuat[i];
    d->ctrl[0] = -1;
    d->ctrl[1] = 1;
    for (int s = 0; s < kSubsteps; ++s) {
      tracking_.apply(d, hand_body_, mocap_id_, hand_dof_);
      mj_step(model(), d);
    }
  }
}

void Task::write_frame(double frame[kFrameDim]) const {
  const Vec3 hand = body_pos(hand_body_);
  const Vec3 r = site_pos(right_tip_), l = site_pos(left_tip_);
  const double dist = std::sqrt((r[0] - l[0]) * (r[0] - l[0]) + (r[1] - l[1]) * (r[1] - l[1]) +
                                (r[2] - l[2]) * (r[2] - l[2]));
  frame[0] = hand[0];
  frame[1] = hand[1];
  frame[2] = hand[2];
  frame[3] = std::clamp(dist / kGripperNorm, 0.0, 1.0);
  object_slots(frame + 4);
}

void Task::reset(std::uint64_t seed) {
  const mjModel* m = model();
  mjData* d = data();
  // Meta-World's previous frame: the last one observed (before write_frame below replaces it)
  std::array<double, kFrameDim> previous = construction_frame_;
  if (observed_) std::copy(obs_.begin(), obs_.begin() + kFrameDim, previous.begin());
  observed_ = true;
  mj_resetData(m, d);
  for (int i = 0; i < mjNWARNING; ++i) warnings_seen_[i] = d->warning[i].number;
  // Start the hand where the mocap will hold it, so the 50 settling iterations only settle sag.
  for (int i = 0; i < 3; ++i) d->qpos[hand_qpos_ + i] = info_.hand_init[i] - m->body_pos[3 * hand_body_ + i];
  settle_hand();
  rng_.reseed(derive_seed(seed, info_.name));
  place(rng_);
  mj_forward(m, d);
  episode_faults_ = read_warnings();
  frozen_ = episode_faults_ != 0;
  steps_ = 0;
  write_frame(obs_.data());
  if (reset_obs_ == ResetObs::metaworld)
    std::copy(previous.begin(), previous.end(), obs_.begin() + kFrameDim);
  else
    std::copy(obs_.begin(), obs_.begin() + kFrameDim, obs_.begin() + kFrameDim);
  std::copy(goal_.begin(), goal_.end(), obs_.begin() + 2 * kFrameDim);
}

StepResult Task::step(const float action[kActionDim]) {
  double a[kActionDim];
  for (int i = 0; i < kActionDim; ++i) a[i] = action[i];
  return step(a);
}

StepResult Task::step(const double action[kActionDim]) {
  StepResult result;
  for (int i = 0; i < kActionDim; ++i) {
    if (!std::isfinite(action[i])) {
      result.faults = kFaultNonFiniteAction;
      episode_faults_ |= result.faults;
      return result;
    }
  }
  if (frozen_) {
    result.faults = kFaultFrozen;
    return result;
  }
  const mjModel* m = model();
  mjData* d = data();
  double a[kActionDim];
  for (int i = 0; i < kActionDim; ++i) a[i] = std::clamp(action[i], -1.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    double& p = d->mocap_pos[3 * mocap_id_ + i];
    p = std::clamp(p + kActionScale * a[i], info_.hand_low[i], info_.hand_high[i]);
  }
  for (int i = 0; i < 4; ++i) d->mocap_quat[4 * mocap_id_ + i] = kDownQuat[i];
  d->ctrl[0] = a[3];
  d->ctrl[1] = -a[3];
  for (int s = 0; s < kSubsteps; ++s) {
    tracking_.apply(d, hand_body_, mocap_id_, hand_dof_);
    mj_step(m, d);
    result.faults |= read_warnings();
  }
  if (result.faults) {
    frozen_ = true;
    episode_faults_ |= result.faults;
    return result;
  }
  std::copy(obs_.begin(), obs_.begin() + kFrameDim, obs_.begin() + kFrameDim);
  write_frame(obs_.data());
  ++steps_;
  result.success = evaluate_success();
  return result;
}

void Task::learner_input(float out[kInputDim]) const {
  for (int i = 0; i < kObsDim; ++i) out[i] = static_cast<float>(obs_[i]);
  for (int i = 0; i < kNumTasks; ++i) out[kObsDim + i] = (i == info_.index) ? 1.0f : 0.0f;
}

}  // namespace tdgr
