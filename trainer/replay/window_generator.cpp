#include "trainer/replay/window_generator.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>

#include "trainer/faster_of_two.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

namespace {

diffusion::TemporalUnetConfig small_with_input_skip() {
  diffusion::TemporalUnetConfig c = diffusion::TemporalUnetConfig::small();
  c.input_skip = true;
  return c;
}

diffusion::TemporalUnetConfig tiny() {
  diffusion::TemporalUnetConfig c = diffusion::TemporalUnetConfig::small();
  c.dim = 8;
  c.dim_mults = {1, 2};
  return c;
}

}  // namespace

const std::vector<UnetLayout>& unet_layouts() {
  using diffusion::TemporalUnetConfig;
  static const std::vector<UnetLayout> layouts{
      {"tiny", "dim 8, 2 levels (the smoke preset's)", tiny()},
      {"small", "dim 32, 3 levels, no attention (the quick and default presets')",
       TemporalUnetConfig::small()},
      {"small-skip", "small with the noisy input fed to its last conv", small_with_input_skip()},
      {"quarter", "the paper's layout at a quarter of its width (dim 32)",
       TemporalUnetConfig::quarter_paper()},
      {"paper", "the reference's generator (dim 128; the paper preset's)", TemporalUnetConfig::paper()},
  };
  return layouts;
}

std::string unet_layout_list() {
  std::string list;
  for (const UnetLayout& l : unet_layouts()) list += (list.empty() ? "" : ", ") + std::string(l.name);
  return list;
}

const UnetLayout* find_unet_layout(const std::string& name) {
  for (const UnetLayout& l : unet_layouts())
    if (name == l.name) return &l;
  return nullptr;
}

std::string current_unet_layout_name(const std::string& name) { return name == "default" ? "quarter" : name; }

diffusion::TemporalUnetConfig unet_layout(const std::string& name) {
  if (const UnetLayout* l = find_unet_layout(name)) return l->config;
  if (current_unet_layout_name(name) != name)
    throw std::runtime_error("--unet: the layout '" + name + "' is now called '" +
                             current_unet_layout_name(name) + "' (the default preset uses 'small')");
  throw std::runtime_error("--unet: unknown layout '" + name + "'; valid: " + unet_layout_list());
}

WindowGenerator make_unet_generator(const std::string& layout, int horizon, bool time_conditioned,
                                    const GeneratorTraining& cfg, std::uint64_t seed) {
  diffusion::TemporalUnetConfig u = unet_layout(layout).with_traj_time(time_conditioned);
  u.horizon = horizon;
  u.validate();
  return WindowGenerator(
      std::make_unique<diffusion::TemporalUnet<float>>(u, derive_seed(seed, "generator/init")), cfg);
}

WindowGenerator::WindowGenerator(std::unique_ptr<diffusion::Denoiser<float>> net,
                                 const GeneratorTraining& cfg)
    : cfg_(cfg),
      net_(std::move(net)),
      diffusion_(cfg.diffusion),
      opt_(net_->params(), nn::AdamConfig{cfg.lr}),
      ema_(net_->params(), cfg.ema) {
  if (net_->cond_dim() != kNumTasks || net_->data_dim() % kObsDim != 0)
    throw std::invalid_argument(
        "WindowGenerator: the denoiser must take 39 x H states and a 10-wide one-hot");
  if (cfg_.batch_size < 1) throw std::invalid_argument("WindowGenerator: batch_size must be positive");
  if (cfg_.shards < 1 || cfg_.shards > cfg_.batch_size)
    throw std::invalid_argument("WindowGenerator: shards must be 1 to the batch size");
  horizon_ = net_->data_dim() / kObsDim;
}

void WindowGenerator::record_real(const Dataset& ds, const std::vector<int>& trajectories) {
  const std::vector<int> task_index = trajectory_task_indices(ds);
  for (int t : trajectories) {
    int& m = max_length_[static_cast<size_t>(task_index[t])];
    m = std::max(m, ds.trajectories[t].length);
  }
  if (cfg_.standardize) standardizer_.fit_new_tasks(ds, trajectories);
  if (cfg_.anchor_spread) anchor_.fit_new_tasks(ds, trajectories);
}

std::vector<int> WindowGenerator::seen_tasks() const {
  std::vector<int> s;
  for (int k = 0; k < kNumTasks; ++k)
    if (max_length_[k] > 0) s.push_back(k);
  return s;
}

double WindowGenerator::train(const WindowSource& data, long steps, std::uint64_t seed,
                              const std::function<void(long, long, double)>& on_progress, long report_every) {
  if (data.size() == 0) throw std::runtime_error("generator training data is empty");
  if (data.horizon() != horizon()) throw std::invalid_argument("WindowGenerator::train: horizon differs");
  // Each batch row is read (and standardised) when it is drawn: no copy of the training set.
  const Eigen::Index n = data.size(), B = std::min<Eigen::Index>(cfg_.batch_size, n);
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Rng shuffle(derive_seed(seed, "generator/shuffle")), noise(derive_seed(seed, "generator/noise"));
  Eigen::Index cursor = n;  // forces a shuffle before the first batch
  diffusion::MatF xb(B, static_cast<Eigen::Index>(kObsDim) * horizon()), cb(B, kNumTasks);
  std::vector<double> tb(static_cast<size_t>(B));
  double loss_sum = 0, last_mean = 0;
  long in_interval = 0;
  FasterOfTwo on_team;  // second way: the step on the team
  int team_active = 1;
  for (long s = 0; s < steps; ++s) {
    cb.setZero();
    for (Eigen::Index r = 0; r < B; ++r) {
      if (cursor == n) {  // a fresh pass in a fresh order (Fisher-Yates)
        for (Eigen::Index i = n - 1; i > 0; --i)
          std::swap(order[i], order[shuffle.next_u64() % static_cast<std::uint64_t>(i + 1)]);
        cursor = 0;
      }
      const Eigen::Index i = order[cursor++];
      const int task = data.task(i);
      data.copy_window(i, xb.row(r).data());
      if (cfg_.standardize) standardizer_.encode_window(xb.row(r).data(), task, horizon());
      cb(r, task) = 1.0f;
      tb[r] = data.start(i);
    }
    const long long step_index = opt_.steps();  // before Adam increments it
    const std::vector<double>* traj_t = time_conditioned() ? &tb : nullptr;
    if (cfg_.shards > 1) {  // whole passes on replicas, one a shard (the team runs them as parts)
      const size_t extra = static_cast<size_t>(std::min<Eigen::Index>(cfg_.shards, B)) - 1;  // shard 0: net_
      while (replicas_.size() < extra) replicas_.emplace_back(*net_);
      replicas_.erase(replicas_.begin() + static_cast<std::ptrdiff_t>(extra), replicas_.end());
      loss_sum += diffusion_.train_step_sharded(*net_, replicas_, opt_, xb, &cb, traj_t, noise, team_);
    } else {
      // On the team or alone, whichever is faster now (the same numbers either way): the small U-net's
      // products are too small to gain from a second core, the paper's gain 1.5x (nn/team_product.hpp).
      const int active = team_ ? team_->active() : 1;
      if (active != team_active) {
        team_active = active;
        on_team.reset_second();
      }
      const bool use_team = active > 1 && on_team.choose_second();
      const auto t0 = std::chrono::steady_clock::now();
      {
        const TeamScope scope(use_team ? team_ : nullptr);  // the net's layers and Adam find the team here
        loss_sum += diffusion_.train_step(*net_, opt_, xb, &cb, traj_t, noise);
      }
      if (active > 1)
        on_team.record(use_team,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    ema_.update(step_index);
    ++in_interval;
    if ((s + 1) % report_every == 0 || s + 1 == steps) {
      last_mean = loss_sum / in_interval;
      if (on_progress) on_progress(s + 1, steps, last_mean);
      loss_sum = 0;
      in_interval = 0;
    }
  }
  ema_net_stale_ = true;
  return last_mean;
}

diffusion::Denoiser<float>& WindowGenerator::ema_model() {
  if (!ema_net_) ema_net_ = net_->clone();
  if (ema_net_stale_) {
    ema_.copy_to(ema_net_->params());
    ema_net_stale_ = false;
  }
  return *ema_net_;
}

WindowSet WindowGenerator::sample(const std::vector<int>& tasks, const std::vector<double>& starts,
                                  const diffusion::SampleOptions& opt) {
  const Eigen::Index n = static_cast<Eigen::Index>(tasks.size());
  if (time_conditioned() && starts.size() != tasks.size())
    throw std::invalid_argument("WindowGenerator::sample: one start per window is required");
  WindowSet w;
  w.horizon = horizon();
  w.cond.setZero(n, kNumTasks);
  for (Eigen::Index i = 0; i < n; ++i) w.cond(i, tasks[i]) = 1.0f;
  w.task = tasks;
  w.start = time_conditioned() ? starts : std::vector<double>(tasks.size(), 0.0);
  if (n == 0) {
    w.x.resize(0, static_cast<Eigen::Index>(kObsDim) * horizon());
    return w;
  }
  w.x = diffusion_
            .sample(ema_model(), static_cast<int>(n), &w.cond, time_conditioned() ? &w.start : nullptr, opt)
            .x;
  if (cfg_.standardize) standardizer_.decode(w);
  if (cfg_.anchor_spread) anchor_.apply(w, time_conditioned());
  return w;
}

double WindowGenerator::average_loss(const WindowSet& raw, std::uint64_t seed, int repeats) {
  WindowSet encoded;
  if (cfg_.standardize) {
    encoded = raw;
    standardizer_.encode(encoded);
  }
  const WindowSet& data = cfg_.standardize ? encoded : raw;
  return diffusion_.average_loss(ema_model(), data.x, &data.cond, time_conditioned() ? &data.start : nullptr,
                                 seed, repeats);
}

ModelState WindowGenerator::save_state(const std::string& name) {
  ModelState s = capture_model(name, net_->params(), &opt_);
  const nn::ParamList<float> params = net_->params();
  for (size_t i = 0; i < params.size(); ++i)
    s.buffers.push_back(tensor_of("ema/" + params[i]->name, ema_.shadow()[i]));
  nn::Matrix<float> lengths(1, kNumTasks);
  for (int k = 0; k < kNumTasks; ++k) lengths(0, k) = static_cast<float>(max_length_[k]);
  s.buffers.push_back(tensor_of("max_trajectory_length", lengths));
  if (cfg_.standardize) {
    s.buffers.push_back(tensor_of("standardize/mean", standardizer_.mean()));
    s.buffers.push_back(tensor_of("standardize/scale", standardizer_.scale()));
  }
  if (cfg_.anchor_spread) {
    s.buffers.push_back(tensor_of("spread/within", anchor_.within()));
    s.buffers.push_back(tensor_of("spread/pooled", anchor_.pooled()));
    s.buffers.push_back(tensor_of("spread/frames", anchor_.frames()));
  }
  return s;
}

void WindowGenerator::load_state(const ModelState& s, const std::string& source) {
  restore_model(s, net_->params(), &opt_, source);
  const std::string where = source + ": model '" + s.name + "'";
  const nn::ParamList<float> params = net_->params();
  const size_t expected = params.size() + 1 + (cfg_.standardize ? 2 : 0) + (cfg_.anchor_spread ? 3 : 0);
  if (s.buffers.size() != expected)
    throw std::runtime_error(
        where + ": buffers: expected " + std::to_string(expected) + " tensors (EMA weights, lengths" +
        (cfg_.standardize ? ", standardisation" : "") + (cfg_.anchor_spread ? ", spread anchor" : "") +
        "), found " + std::to_string(s.buffers.size()));
  for (size_t i = 0; i < params.size(); ++i) {
    if (s.buffers[i].name != "ema/" + params[i]->name)
      throw std::runtime_error(where + ": buffer " + std::to_string(i) + ": expected 'ema/" +
                               params[i]->name + "', found '" + s.buffers[i].name + "'");
    copy_into(s.buffers[i], ema_.shadow()[i], where);
  }
  nn::Matrix<float> lengths(1, kNumTasks);
  copy_into(s.buffers[params.size()], lengths, where);
  for (int k = 0; k < kNumTasks; ++k) max_length_[k] = static_cast<int>(lengths(0, k));
  if (cfg_.standardize) {
    nn::Matrix<float> mean(kNumTasks, kObsDim), scale(kNumTasks, kObsDim);
    copy_into(s.buffers[params.size() + 1], mean, where);
    copy_into(s.buffers[params.size() + 2], scale, where);
    standardizer_.set(mean, scale, where);
    for (int k = 0; k < kNumTasks; ++k)
      if (standardizer_.fitted(k) != (max_length_[k] > 0))
        throw std::runtime_error(
            where + ": standardisation: task " + std::to_string(k) +
            (max_length_[k] > 0 ? " was seen but has no fit" : " has a fit but was never seen"));
  }
  if (cfg_.anchor_spread) {
    const size_t at = params.size() + 1 + (cfg_.standardize ? 2 : 0);
    nn::Matrix<float> within(kNumTasks, kObsDim), pooled(kNumTasks, kObsDim), frames(1, kNumTasks);
    copy_into(s.buffers[at], within, where);
    copy_into(s.buffers[at + 1], pooled, where);
    copy_into(s.buffers[at + 2], frames, where);
    anchor_.set(within, pooled, frames, where);
    for (int k = 0; k < kNumTasks; ++k)
      if (anchor_.fitted(k) && max_length_[k] == 0)
        throw std::runtime_error(where + ": spread anchor: task " + std::to_string(k) +
                                 " has a fit but was never seen");
  }
  ema_net_stale_ = true;
}

}  // namespace tdgr
