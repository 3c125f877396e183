#pragma once
// Policy inference with no simulator: the runtime core (library tdgr_runtime_core: this file,
// policy_model, mlp, arena, status, generator_file). It builds for any target with a C++17 compiler,
// needs neither MuJoCo nor a file system, and references no heap allocation at all: no malloc, free,
// operator new or delete, not even in a path never taken (tests/heapfree links it into a program where
// they trap, and checks its symbols).
//
// Lifecycle: load_policy (verify the caller's byte buffer) -> plan_policy_inference (the arena's bytes
// and alignment, nothing reserved) -> the caller provides the arena (a static array is enough) ->
// PolicyInference::init (lays it out) -> act ... act. The control loop (tdgr/policy_loop.hpp) lays
// the same activations out after its latency rings and runs the same policy_step.
//
// Sizing for a target: the arena holds float32 activations at 64-byte aligned offsets, so its size
// depends only on the model's widths, never on the target's pointer size; `tdgr-run inspect MODEL` on
// any host prints it ("inference alone: arena N bytes, aligned to 64"), and
// tests/core/test_core_policy.cpp checks that the target's plan equals the host's.
#include <cstddef>

#include "tdgr/arena.hpp"
#include "tdgr/policy_model.hpp"
#include "tdgr/status.hpp"

namespace tdgr {

constexpr std::size_t kModelBufferAlignment = 8;  // load_policy's requirement (64 puts rows on cache lines)

// Where one policy step keeps its activations.
struct PolicyBuffers {
  float* input = nullptr;    // input_dim floats: observation, one-hot, after normalisation
  float* scratch = nullptr;  // MlpView::scratch_floats(): the hidden layers
  float* output = nullptr;   // action_dim floats: the network's raw output
};

// The activations' one layout on an arena, each part at kArenaAlignment: "activations: input",
// "activations: hidden", "activations: output". On a planning arena the pointers are null and only the
// layout is recorded; on a real one that is too small, Arena::failed() is set.
PolicyBuffers lay_out_policy_buffers(Arena& arena, const PolicyModel& model);

// One step on laid-out buffers. On entry b.input[0, obs_dim) holds the observation; the rest of the
// input is zeroed, the one-hot of task_index (0 .. num_tasks-1, not checked here) set to 1, the input
// normalised, the network run, the output de-normalised and clipped into action[0, action_dim). Returns
// false when an output was not finite before clipping (action then holds what was computed);
// *saturated (when given) says whether the clip box changed any component. Never allocates, throws or
// logs.
bool policy_step(const PolicyModel& model, int task_index, const PolicyBuffers& b, float* action,
                 bool* saturated = nullptr);

struct InferencePlan {
  std::size_t arena_bytes = 0;                    // the arena PolicyInference::init needs
  std::size_t arena_alignment = kArenaAlignment;  // ... at an address that is a multiple of this
  std::size_t model_bytes = 0;                    // the model's buffer (weights are used in place)
  std::size_t model_alignment = kModelBufferAlignment;
  int num_parts = 0;
  ArenaRecord parts[Arena::kMaxRecords];
};

// The exact arena PolicyInference::init will carve for this model. Reserves nothing.
Status plan_policy_inference(const PolicyModel& model, InferencePlan* plan);

// A loaded model bound to an arena: observation -> action with no other memory.
class PolicyInference {
 public:
  // `arena` must be kArenaAlignment-aligned and hold plan_policy_inference()'s arena_bytes; it, the
  // model and the model's buffer must outlive this object.
  Status init(const PolicyModel& model, void* arena, std::size_t bytes);

  // action[0, action_dim) for observation obs[0, obs_dim) and the task with one-hot index task_index.
  // False for a task index out of range (action untouched) or a non-finite output (see policy_step).
  bool act(int task_index, const float* obs, float* action);

  const PolicyModel* model() const { return model_; }
  const Arena& arena() const { return arena_; }
  const PolicyBuffers& buffers() const { return buffers_; }

 private:
  const PolicyModel* model_ = nullptr;
  Arena arena_;
  PolicyBuffers buffers_;
};

}  // namespace tdgr
