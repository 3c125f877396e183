#pragma once
// An exported policy (schema/policy.fbs, identifier TDGP, size-prefixed), loaded from a buffer the caller
// owns (a file read into it, or a mapped file) and verified in full: the FlatBuffers Verifier, the
// identifier, the schema version, every shape and dimension, the activations, and that every weight, bias,
// normalisation and clip value is finite. The result is a set of views into the buffer (the weights are
// used in place, never copied), valid while the buffer lives. Loading never throws, aborts or allocates.
#include <cstddef>
#include <cstdint>

#include "tdgr/checksum.hpp"
#include "tdgr/mlp.hpp"
#include "tdgr/reset_obs.hpp"
#include "tdgr/status.hpp"

namespace tdgr {

namespace fb {
struct Policy;
}

// schema/policy.fbs: 1 without ownership masks, 2 with them (PackNet), 3 with int8 weights; all load.
constexpr std::uint32_t kPolicySchemaVersion = 1;
constexpr std::uint32_t kMaskedPolicySchemaVersion = 2;
constexpr std::uint32_t kInt8PolicySchemaVersion = 3;
constexpr int kMaxPolicyTasks = 64;
constexpr int kMaxPolicyDim = 1 << 16;  // any layer width or input/output size
constexpr int kMaxPolicyActionDim = 16;
constexpr float kMaxActionBound = 1e6f;  // a clip box beyond this is a damaged file, not a robot

struct PolicyModel {
  const fb::Policy* root = nullptr;  // the verified table (for names and provenance)
  MlpView mlp;
  int obs_dim = 0, action_dim = 0, num_tasks = 0, onehot_offset = 0;
  // Normalisation and clipping: nullptr where the file has none.
  const float* input_scale = nullptr;
  const float* input_offset = nullptr;
  const float* output_scale = nullptr;
  const float* output_offset = nullptr;
  const float* action_low = nullptr;
  const float* action_high = nullptr;
  // PackNet: per task, the highest owner stage whose weights act for it (the layers' owner masks are in
  // mlp); nullptr for a policy without masks.
  const std::uint8_t* task_owner_limit = nullptr;
  std::size_t file_bytes = 0;
  ChecksumCheck checksum;        // verified, or absent in a file written before checksums
  std::size_t weight_bytes = 0;  // bytes of weights, int8 scales and biases one forward reads
  long long num_params = 0;
  // How the trainer's evaluation started its episodes (provenance.reset_obs; fresh without provenance):
  // tdgr-run's default, so that its success compares with the trainer's.
  ResetObs reset_obs = ResetObs::fresh;

  int input_dim() const { return mlp.input_dim(); }
  bool masked() const { return task_owner_limit != nullptr; }
  // mlp_forward's owner limit for task i (kEveryOwner without masks).
  int owner_limit(int i) const { return task_owner_limit ? task_owner_limit[i] : kEveryOwner; }
  // The model's one-hot index of a task name (with or without -v2); -1 if the model does not know it.
  int task_index(const char* name) const;
  const char* task_name(int i) const;
  const char* producer() const;
  // The trainer's measured success of task i after the exported stage; negative if unknown.
  double trainer_success(int i) const;
};

// Verifies data[0 .. size) as a policy and fills *out. `data` must be 8-byte aligned and stay alive and
// unchanged while the model is used. On failure *out is left empty and the status says what is wrong
// ("not a tdgr policy", "layers[2].weight: expected 262144 numbers, found 12", ...). Masks are checked
// against their weights: a weight no stage owns must be 0, and every owner must be some task's limit or
// below it (a mask that would drop a trained weight from every task is refused).
Status load_policy(const void* data, std::size_t size, PolicyModel* out);

}  // namespace tdgr
