#pragma once
// The runtime's control loop for an exported policy: observation -> policy -> action -> MuJoCo steps,
// once per control period of the task (kSubsteps x timestep = 12.5 ms), with memory fixed before the
// loop starts.
//
// Lifecycle: load_policy (verify) -> plan_policy_run (bytes needed, nothing reserved) -> the caller
// reserves one arena of plan.arena_bytes -> PolicyLoop::init (lays the arena out) -> run_episode ...
// After init nothing allocates, throws or logs: activations, scratch and the latency samples live in the
// arena, the weights stay in the model's buffer, and MuJoCo's model and data were made by the task.
//
// Faults and their rule:
//  - a non-finite policy output (impossible for a verified model on finite inputs, but checked every
//    step): the action is replaced by the last safe action of the episode (zero motion, gripper effort
//    of the last finite action; all zero before the first), and counted;
//  - a MuJoCo warning (bad acceleration, contact or constraint buffer full, bad state): the task freezes
//    the episode (tdgr/task.hpp), the loop counts it per kind and ends the episode as a failure; the
//    next reset starts clean;
//  - a deadline miss (the step's compute latency above the deadline, by default the control period):
//    counted; the late action is still applied (the freshest one there is);
//  - with LoopOptions::realtime, an overrun (policy + physics longer than the period): counted, and the
//    next step starts at once instead of waiting for a tick already past;
//  - not a fault, reported beside them: a saturated action (an output outside the clip box, clipped).
#include <cstddef>
#include <cstdint>

#include "tdgr/arena.hpp"
#include "tdgr/control_loop.hpp"
#include "tdgr/policy_inference.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/task.hpp"

namespace tdgr {

// The seed of episode `episode` of task `task` under run seed `seed`: the trainer's evaluation seeds
// (trainer/evaluate.hpp eval_episode_seed), so the runtime can be compared with what the trainer measured.
std::uint64_t policy_episode_seed(std::uint64_t seed, const char* task, int episode);

// Control period of a task's scene: kSubsteps MuJoCo steps.
double control_period_s(const mjModel* m);

struct LoopOptions {
  int max_steps = 200;
  bool stop_at_success = true;
  std::size_t latency_capacity = 20000;  // samples kept per latency series (the newest, as a ring)
  double deadline_s = 0;                 // <= 0: the task's control period
  // Pace the loop on the wall clock: each step starts one control period after the previous one (sleeping
  // in between). A step that ends after its successor's start is an overrun; the schedule restarts then.
  bool realtime = false;
  // realtime: the last spin_s of each wait for the next tick is spent spinning on the clock instead of
  // sleeping, so the step starts on a core that is awake and running the loop (a core woken from idle
  // starts late and, on a virtual machine, after the host has run others on it)
  double spin_s = 0;
  // realtime: at the start of that spin, read the policy's weights once (mlp_touch), so the step finds
  // them in the caches instead of in DRAM
  bool warm_weights = false;
};

// MuJoCo's bytes for a compiled scene, computed from the model alone (mj_makeData's layout): the model
// (struct and buffer) and the data (struct, buffer, stack).
struct MujocoMemory {
  std::size_t model_bytes = 0;
  std::size_t data_bytes = 0;
  std::size_t data_buffer_bytes = 0;  // mjData::nbuffer
  std::size_t stack_bytes = 0;        // nstack mjtNums
};
MujocoMemory mujoco_memory(const mjModel* m);

struct RunPlan {
  std::size_t arena_bytes = 0;  // the one arena: activations, scratch, latency samples
  int num_parts = 0;
  ArenaRecord parts[Arena::kMaxRecords];
  std::size_t model_file_bytes = 0;  // the caller's model buffer (weights used in place)
  MujocoMemory mujoco;
  std::size_t loop_object_bytes = 0;  // sizeof(PolicyLoop): counters and views, wherever the caller puts it
  std::size_t total() const {
    return arena_bytes + model_file_bytes + mujoco.model_bytes + mujoco.data_bytes + loop_object_bytes;
  }
};

// The exact bytes a PolicyLoop for this model on this scene will use. Reserves nothing.
Status plan_policy_run(const PolicyModel& model, const mjModel* scene, const LoopOptions& opt, RunPlan* plan);

struct LatencySummary {
  long count = 0;  // samples summarised (at most the capacity: the newest)
  long total = 0;  // steps measured
  double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0, mean_us = 0;
  long deadline_misses = 0;
};

struct FaultCounts {
  long non_finite_action = 0;  // policy outputs replaced by the last safe action
  long bad_qacc = 0, contact_full = 0, constraint_full = 0, bad_state = 0;
  long faulted_episodes = 0;  // episodes ended by a MuJoCo fault
  long deadline_misses = 0;
  long overruns = 0;  // realtime only: steps (policy + physics) longer than the control period
  // Not a fault: steps whose policy output lay outside the clip box in some component (the clip is the
  // design; a policy that lives there, e.g. outputs of 1e30, shows it here).
  long saturated_actions = 0;
  long mujoco() const { return bad_qacc + contact_full + constraint_full + bad_state; }
  long total() const { return non_finite_action + mujoco() + deadline_misses + overruns; }
  FaultCounts& operator+=(const FaultCounts& o) {
    non_finite_action += o.non_finite_action;
    bad_qacc += o.bad_qacc;
    contact_full += o.contact_full;
    constraint_full += o.constraint_full;
    bad_state += o.bad_state;
    faulted_episodes += o.faulted_episodes;
    deadline_misses += o.deadline_misses;
    overruns += o.overruns;
    saturated_actions += o.saturated_actions;
    return *this;
  }
};

class PolicyLoop final : public Controller {
 public:
  PolicyLoop() = default;
  PolicyLoop(const PolicyLoop&) = delete;
  PolicyLoop& operator=(const PolicyLoop&) = delete;

  // Lays the arena out for this model and task. `arena` must be kArenaAlignment-aligned and hold at
  // least plan_policy_run()'s arena_bytes. The model, its buffer, the task and the arena must outlive
  // the loop.
  Status init(const PolicyModel& model, Task& task, const LoopOptions& opt, void* arena, std::size_t bytes);

  // One episode from reset(seed). Never allocates or throws.
  EpisodeResult run_episode(std::uint64_t seed);

  // The policy's action for the task's current observation (normalised, run, de-normalised, clipped);
  // a non-finite output is replaced by the last safe action and counted. Also the Controller interface.
  void act(const Task& task, double action[kActionDim]) override;

  // Percentiles over the kept samples; reorders them (call between episodes, not inside one).
  LatencySummary policy_latency() { return summarize(policy_); }
  LatencySummary step_latency() { return summarize(step_); }
  const FaultCounts& faults() const { return faults_; }
  void reset_stats();

  const Arena& arena() const { return arena_; }
  double deadline_s() const { return deadline_s_; }
  // The model input and output of the last act() (input_dim and action_dim floats), for tests.
  const float* last_input() const { return buffers_.input; }
  const float* last_output() const { return buffers_.output; }

 private:
  struct Series {
    std::uint32_t* samples = nullptr;  // a ring of LoopOptions::latency_capacity nanosecond values
    long count = 0, misses = 0;
    std::uint32_t max_ns = 0;
    double sum_ns = 0;
  };
  LatencySummary summarize(Series& s) const;
  void record(Series& s, std::uint32_t ns, bool count_miss);

  const PolicyModel* model_ = nullptr;
  Task* task_ = nullptr;
  LoopOptions opt_;
  Arena arena_;
  int onehot_index_ = -1;
  double deadline_s_ = 0;
  std::uint32_t deadline_ns_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t spin_ns_ = 0;
  unsigned touched_ = 0;  // mlp_touch's sums, kept so its reads stay
  PolicyBuffers buffers_;
  Series policy_, step_;
  double safe_action_[kActionDim] = {0, 0, 0, 0};
  FaultCounts faults_;
};

}  // namespace tdgr
