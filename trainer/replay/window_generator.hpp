#pragma once
// The generator of t-DGR and DGR: a diffusion model over windows of states (a temporal U-net), conditioned
// on the task one-hot and (t-DGR) on the window's first trajectory timestep, with its Adam state, its EMA
// (replay is sampled from the EMA weights, as the reference) and the longest real trajectory of every
// task it has been trained on. The step counter, weights, optimiser and EMA persist across stages.
//
// The longest lengths are what t-DGR's replay conditions on (every timestep 0 .. max - 1 of a task is
// generated once per replayed trajectory); they come from the real trajectories the generator was
// trained on, never from the reference's over-long `maxi` values. A task with a recorded length is a
// task the generator has seen; that is how replay knows which tasks to replay, without knowing where a
// task ends in the stream.
//
// CRIL's start-state generator is the same object over windows of one state (H = 1) with an MLP denoiser.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tdgr/task.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/diffusion/ema.hpp"
#include "trainer/diffusion/gaussian_diffusion.hpp"
#include "trainer/diffusion/temporal_unet.hpp"
#include "trainer/replay/spread_anchor.hpp"
#include "trainer/replay/task_standardizer.hpp"
#include "trainer/replay/windows.hpp"
#include "trainer/thread_team.hpp"

namespace tdgr {

struct GeneratorTraining {
  diffusion::DiffusionConfig diffusion;
  diffusion::EmaConfig ema;
  double lr = 1e-4;
  int batch_size = 32;
  // Standardise each task's windows per channel before diffusion (replay/task_standardizer.hpp).
  bool standardize = false;
  // Rescale each replayed task's variety to the data's after sampling (replay/spread_anchor.hpp).
  bool anchor_spread = false;
  // 1: each step is one pass over the batch, its larger products split over the team; S > 1: the batch
  // is cut into S shards, each a whole pass on its own replica of the net, run as the team's parts and
  // summed in order (GaussianDiffusion::train_step_sharded). Either way the results do not depend on
  // the thread count; S changes them (float sums in another order).
  int shards = 1;
};

class WindowGenerator {
 public:
  // net: an initialised denoiser over 39 x H channel-major windows with a 10-wide one-hot condition.
  WindowGenerator(std::unique_ptr<diffusion::Denoiser<float>> net, const GeneratorTraining& cfg);

  bool time_conditioned() const { return net_->uses_traj_time(); }
  int horizon() const { return horizon_; }
  long long steps() const { return opt_.steps(); }
  long long num_params() const { return nn::count_params(net_->params()); }

  // Records the longest of these real trajectories per task and, when standardising (anchoring), fits
  // the standardisation (the spread anchor) of every task met here for the first time.
  void record_real(const Dataset& ds, const std::vector<int>& trajectories);
  bool standardizes() const { return cfg_.standardize; }
  const TaskStandardizer& standardizer() const { return standardizer_; }
  bool anchors_spread() const { return cfg_.anchor_spread; }
  const SpreadAnchor& spread_anchor() const { return anchor_; }
  // 0 for a task the generator has not seen.
  int max_length(int task) const { return max_length_[static_cast<size_t>(task)]; }
  std::vector<int> seen_tasks() const;

  // The team train() splits each step's work over (nullptr: the calling thread alone); the results are
  // the same either way (thread_team.hpp, nn/team_product.hpp).
  void set_team(ThreadTeam* team) { team_ = team; }

  // `steps` optimiser steps on minibatches of `data`, in shuffled passes drawn from `seed`. on_progress
  // (steps done, steps, mean loss since the last call) is called every `report_every` steps and at the
  // end. Returns the mean loss of the last report interval.
  double train(const WindowSource& data, long steps, std::uint64_t seed,
               const std::function<void(long, long, double)>& on_progress, long report_every = 500);
  double train(const WindowSet& data, long steps, std::uint64_t seed,
               const std::function<void(long, long, double)>& on_progress, long report_every = 500) {
    return train(WindowSource(data), steps, seed, on_progress, report_every);
  }

  // Windows of the given tasks, from the EMA weights; starts are the trajectory timesteps to condition
  // on (ignored, and may be empty, without time conditioning). The result's start and task are filled.
  // When anchoring, each task's variety is set back to the data's over the windows sampled together
  // at the same (task, start) (replay/spread_anchor.hpp).
  WindowSet sample(const std::vector<int>& tasks, const std::vector<double>& starts,
                   const diffusion::SampleOptions& opt);

  // The EMA model's average diffusion loss on `data` (the paper's figure 4), reproducible from seed.
  double average_loss(const WindowSet& data, std::uint64_t seed, int repeats = 1);

  // Weights, Adam state, EMA shadow, lengths, (when standardising) the standardisation and (when
  // anchoring) the spread anchor, as one checkpoint model.
  ModelState save_state(const std::string& name);
  void load_state(const ModelState& state, const std::string& source);

 private:
  diffusion::Denoiser<float>& ema_model();

  GeneratorTraining cfg_;
  std::unique_ptr<diffusion::Denoiser<float>> net_;
  int horizon_ = 1;
  diffusion::GaussianDiffusion diffusion_;
  nn::Adam<float> opt_;
  diffusion::Ema<float> ema_;
  std::unique_ptr<diffusion::Denoiser<float>> ema_net_;  // a clone holding the EMA weights
  bool ema_net_stale_ = true;
  std::array<int, kNumTasks> max_length_{};
  TaskStandardizer standardizer_;
  SpreadAnchor anchor_;
  ThreadTeam* team_ = nullptr;
  std::vector<diffusion::ShardReplica> replicas_;  // the nets of shards 1 .. S-1 (shard 0: net_)
};

// A temporal U-net window generator of the layout a run names (unet_layouts()), with or without
// trajectory-time conditioning, initialised from seed.
WindowGenerator make_unet_generator(const std::string& layout, int horizon, bool time_conditioned,
                                    const GeneratorTraining& cfg, std::uint64_t seed);

// The U-net layouts a run may name (`--unet`, config.json's replay.unet, generator.tdgrg's layout): the
// one list of them.
struct UnetLayout {
  const char* name;
  const char* summary;
  diffusion::TemporalUnetConfig config;
};
const std::vector<UnetLayout>& unet_layouts();
const UnetLayout* find_unet_layout(const std::string& name);  // nullptr: no such layout
// The layout's config; throws std::runtime_error naming the valid layouts (or what an old name became).
diffusion::TemporalUnetConfig unet_layout(const std::string& name);
std::string unet_layout_list();  // "tiny, small, small-skip, quarter, paper"
// Today's name of a layout a run from before a rename names ("default" became "quarter": it never was
// the default preset's layout); other names unchanged.
std::string current_unet_layout_name(const std::string& name);

}  // namespace tdgr
