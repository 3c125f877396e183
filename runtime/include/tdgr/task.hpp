#pragma once
// A CW10 task: a MuJoCo scene with Meta-World v2's reset, step, observation and success semantics
// (../shared/spec/cw10-tasks.md §1). Construction loads the scene and allocates everything; reset()
// and step() allocate nothing and never throw.
#include <array>
#include <cstdint>
#include <memory>

#include "tdgr/hand_tracking.hpp"
#include "tdgr/reset_obs.hpp"
#include "tdgr/rng.hpp"
#include "tdgr/scene.hpp"
#include "tdgr/status.hpp"

namespace tdgr {

constexpr int kFrameDim = 18;  // hand(3), gripper(1), object 1 pos+quat(7), object 2 pos+quat(7)
constexpr int kObsDim = 39;    // current frame, previous frame, goal(3)
constexpr int kActionDim = 4;  // dx, dy, dz (mocap metres / 0.01), grip effort
constexpr int kNumTasks = 10;
constexpr int kInputDim = kObsDim + kNumTasks;  // learner input: observation and task one-hot
constexpr int kSubsteps = 5;                    // mj_step calls per env step (0.0125 s)
constexpr double kActionScale = 0.01;
constexpr int kHandResetIterations = 50;

using Vec3 = std::array<double, 3>;

// Fault bits reported by step(). A fault freezes the episode (see Task::step).
enum Fault : std::uint32_t {
  kFaultNone = 0,
  kFaultNonFiniteAction = 1u << 0,  // rejected before simulating
  kFaultBadQacc = 1u << 1,          // MuJoCo reset itself after a bad acceleration
  kFaultContactFull = 1u << 2,      // contacts were dropped
  kFaultConstraintFull = 1u << 3,   // constraints were dropped
  kFaultBadState = 1u << 4,         // non-finite qpos/qvel or another MuJoCo warning
  kFaultFrozen = 1u << 5,           // the episode had already faulted; nothing was simulated
};
const char* fault_name(std::uint32_t bit);

// The static facts of a task (spec §3).
struct TaskInfo {
  const char* name;        // Meta-World name without "-v2"
  int index;               // position in CW10 order = one-hot index
  const char* scene_file;  // under models/
  Vec3 hand_init;
  Vec3 hand_low;  // mocap clip box
  Vec3 hand_high;
  double gain_hint;  // the scripted expert's p (10 or 25), for documentation and tests
};

struct StepResult {
  bool success = false;      // the task's success test after this step
  std::uint32_t faults = 0;  // Fault bits raised by this step
};

class Task {
 public:
  // Public so that subclasses can inherit it; Task is abstract, so only make_task builds one.
  Task(const TaskInfo& info, std::unique_ptr<Scene> scene);
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const TaskInfo& info() const { return info_; }

  // Meta-World reset (§1.3): simulator reset, 50 hand-settling iterations, seeded task placement,
  // forward kinematics, previous frame = current frame. Never allocates.
  void reset(std::uint64_t seed);
  void set_reset_obs(ResetObs mode) { reset_obs_ = mode; }
  ResetObs reset_obs() const { return reset_obs_; }
  // With ResetObs::metaworld: the next reset's previous frame is the construction-time frame again.
  void forget_previous_episode() { observed_ = false; }

  // One env step (§1.2). The action is clipped to [-1, 1]. A non-finite action is rejected: nothing is
  // simulated and kFaultNonFiniteAction is returned. After any MuJoCo fault the episode is frozen
  // until the next reset: the observation stays at the last good one, success is false, and every
  // further step returns kFaultFrozen. This mirrors Meta-World, which keeps returning the last stable
  // observation after a simulation error, and makes a fault impossible to miss.
  StepResult step(const double action[kActionDim]);
  StepResult step(const float action[kActionDim]);

  const double* observation() const { return obs_.data(); }
  // 49 numbers: observation followed by the one-hot of info().index.
  void learner_input(float out[kInputDim]) const;
  bool success() const { return !frozen_ && evaluate_success(); }
  bool frozen() const { return frozen_; }
  std::uint32_t episode_faults() const { return episode_faults_; }
  int steps() const { return steps_; }
  const Vec3& goal() const { return goal_; }

  const mjModel* model() const { return scene_->model(); }
  mjData* data() const { return scene_->data(); }

 protected:
  friend Status bind_task(Task& task);
  // Resolve the names this task needs in the scene; called once after construction.
  virtual Status bind() = 0;
  // Place objects and goal from rng (§3 "Reset"), writing qpos/qvel or model body positions. The base
  // runs forward kinematics afterwards.
  virtual void place(Rng& rng) = 0;
  // Indices 4..17 of the frame: object 1 position and quaternion, object 2 position and quaternion.
  virtual void object_slots(double slots[14]) const = 0;
  virtual bool evaluate_success() const = 0;

  // Helpers for subclasses. Each returns a status naming the missing element.
  Status find(mjtObj type, const char* name, int* id) const;
  Status find_joint(const char* name, int* qpos_adr, int* dof_adr) const;
  // A body on a free joint: the body, a geom of it (-1 if none was asked for) and the joint's addresses.
  struct FreeBody {
    int body = -1, geom = -1, qpos = -1, dof = -1;
  };
  Status find_free_body(const char* body, const char* geom_or_null, const char* joint, FreeBody* out) const;
  // Puts a free joint's body at pos, unrotated (quaternion 1, 0, 0, 0) and at rest.
  void place_free_body(int qpos_adr, int dof_adr, const Vec3& pos);
  // Object slots of a one-object task: object 1 at p (its quaternion, slots 3..6, is the caller's) and
  // an empty object 2.
  static void one_object_slots(const Vec3& p, double slots[14]);

  // Moves a static fixture (a body without joints) by writing the model's body position, as
  // Meta-World does; the task owns its model, so this touches no one else. Takes effect at the next
  // forward kinematics (the base runs one after place()).
  void move_fixture(int body, const Vec3& pos) {
    for (int i = 0; i < 3; ++i) scene_->model()->body_pos[3 * body + i] = pos[i];
  }

  Vec3 body_pos(int body) const;
  Vec3 site_pos(int site) const;
  Vec3 geom_pos(int geom) const;
  // MuJoCo's world quaternion of a body (w, x, y, z).
  void body_quat_wxyz(int body, double q[4]) const;
  // Quaternion of a rotation matrix in scipy's convention (x, y, z, w), as Meta-World's as_quat().
  static void mat_to_quat_xyzw(const mjtNum* mat, double q[4]);

  Vec3 goal_{0, 0, 0};

 private:
  void settle_hand();
  void write_frame(double frame[kFrameDim]) const;
  std::uint32_t read_warnings();

  TaskInfo info_;
  std::unique_ptr<Scene> scene_;
  Rng rng_;
  int hand_body_ = -1;
  int mocap_id_ = -1;
  int hand_qpos_ = -1;  // three slides x, y, z
  int hand_dof_ = -1;
  HandTracking tracking_;  // the arm's response, from the scene (none: the weld alone)
  int right_tip_ = -1, left_tip_ = -1;
  std::array<int, mjNWARNING> warnings_seen_{};
  std::array<double, kObsDim> obs_{};
  ResetObs reset_obs_ = ResetObs::fresh;
  // ResetObs::metaworld: the frame of the scene's defaults (set when the task is bound), which the next
  // reset shows as the previous frame unless an episode was reset since (then: obs_'s current frame).
  std::array<double, kFrameDim> construction_frame_{};
  bool observed_ = false;  // an episode has been reset since construction or forget_previous_episode()
  int steps_ = 0;
  bool frozen_ = false;
  std::uint32_t episode_faults_ = 0;
};

// Load the scene, construct the task and bind it. Used by the registry's factories.
template <class T>
std::unique_ptr<Task> make_task(const TaskInfo& info, Status* status) {
  auto scene = std::make_unique<Scene>();
  *status = scene->load(info.scene_file);
  if (!status->ok()) return nullptr;
  std::unique_ptr<Task> task(new T(info, std::move(scene)));
  *status = bind_task(*task);
  if (!status->ok()) return nullptr;
  return task;
}

}  // namespace tdgr
