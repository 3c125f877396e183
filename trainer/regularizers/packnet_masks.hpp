#pragma once
// PackNet's weight ownership (Mallya & Lazebnik 2018, the paper's parameter-isolation baseline), as the
// reference runs it (shared/spec/tdgr-reference.md section 6):
//   - every weight of every layer has an owner: the stage that keeps it, or nobody (kUnownedWeight);
//   - a stage trains the weights nobody owns; after every optimizer step the others are put back from a
//     snapshot, so earlier stages' weights stay bit-identical (biases train at the first stage only);
//   - after the stage's epochs, each layer's free weights are pruned by magnitude: the `fraction` of
//     them with the smallest |w| are zeroed and stay free for later stages, the rest become the stage's;
//   - the stage's own weights are then retrained alone (the pruned ones held at zero).
// Acting for a task uses the weights owned by the stages up to the one that learnt it (its owner limit):
// weights of later stages count as zero (tdgr/mlp.hpp), so a learnt task is never overwritten. The
// reference instead evaluates every task on the whole network (its eval(9) quirk); masking per task is
// PackNet as published, and what the exported policy carries.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/checkpoint.hpp"
#include "trainer/learner.hpp"

namespace tdgr {

// What a policy's forward needs to act for each task: an owner mask per layer (nullptr: none) and
// each CW10 task's owner limit. Empty for methods without masks.
struct PolicyMasks {
  std::vector<const std::uint8_t*> layer_owner;
  std::vector<int> task_owner_limit;
};

// The view with the masks' owner arrays attached (unchanged when masks is empty).
MlpView with_masks(MlpView view, const PolicyMasks& masks);

class PackNetMasks {
 public:
  enum class Phase { train, retrain };
  // Owner values are bytes and 255 means nobody: at most this many stages.
  static constexpr int kMaxStages = 255;

  // Before a phase of stage `stage`: sizes the masks to the learner on first use (every weight free) and
  // snapshots the weights that the phase must not change.
  void begin(Learner& learner, int stage, Phase phase);
  // After every optimizer step: puts back every weight and bias the phase does not train.
  void keep_frozen(Learner& learner) const;
  // Of each layer's free weights, zeroes the round(fraction * free) of smallest magnitude (ties by
  // position) and leaves them free; the stage owns the rest.
  void prune(Learner& learner, int stage, double fraction);
  // After the stage: own_task (a CW10 index, -1 for a stage of several tasks) and every task not learnt
  // yet act with the weights of stages up to this one.
  void finish_stage(int stage, int own_task, int num_tasks);

  PolicyMasks policy_masks() const;
  int num_layers() const { return static_cast<int>(owner_.size()); }
  const std::vector<std::uint8_t>& owner(int layer) const { return owner_[static_cast<size_t>(layer)]; }
  // Weights owned by `stage`, over all weights of all layers.
  double owned_share(int stage) const;

  // For checkpoints: "packnet/owner" (one tensor per layer, named as the learner's weights) and
  // "packnet/tasks" (each task's owner limit, -1 before any stage).
  std::vector<ModelState> save_state() const;
  void load_state(const std::vector<ModelState>& models, const std::string& source);

 private:
  bool trainable(std::uint8_t owner) const;

  std::vector<std::vector<std::uint8_t>> owner_;  // per layer, out x in row-major like the weights
  std::vector<std::string> names_;                // the learner's weight names
  std::vector<int> task_limit_;                   // per CW10 task; -1: no stage yet
  std::vector<int> task_learnt_;                  // 1 once a stage of the task's own has finished
  // The phase in progress and its snapshot (weights, then biases, of every layer).
  int stage_ = 0;
  Phase phase_ = Phase::train;
  std::vector<nn::Matrix<float>> weight_snapshot_, bias_snapshot_;
};

}  // namespace tdgr
