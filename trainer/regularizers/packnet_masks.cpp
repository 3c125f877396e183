#include "trainer/regularizers/packnet_masks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tdgr {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The learner's weight and bias tensors, layer by layer.
struct LayerParams {
  std::vector<nn::Param<float>*> weights, biases;
};
LayerParams layer_params(Learner& learner) {
  LayerParams lp;
  for (nn::Param<float>* p : learner.params())
    (ends_with(p->name, ".weight") ? lp.weights : lp.biases).push_back(p);
  if (lp.weights.size() != lp.biases.size()) throw std::logic_error("packnet: a layer without a bias");
  return lp;
}

}  // namespace

MlpView with_masks(MlpView view, const PolicyMasks& masks) {
  for (size_t i = 0; i < masks.layer_owner.size() && i < static_cast<size_t>(view.num_layers); ++i)
    view.layers[i].owner = masks.layer_owner[i];
  return view;
}

bool PackNetMasks::trainable(std::uint8_t owner) const {
  return phase_ == Phase::train ? owner == kUnownedWeight : owner == stage_;
}

void PackNetMasks::begin(Learner& learner, int stage, Phase phase) {
  if (stage < 0 || stage >= kMaxStages)
    throw std::runtime_error("packnet: at most " + std::to_string(kMaxStages) + " stages, this is stage " +
                             std::to_string(stage + 1));
  const LayerParams lp = layer_params(learner);
  if (owner_.empty()) {
    for (const nn::Param<float>* w : lp.weights) {
      owner_.emplace_back(static_cast<size_t>(w->size()), kUnownedWeight);
      names_.push_back(w->name);
    }
  }
  bool same = owner_.size() == lp.weights.size();
  for (size_t l = 0; same && l < owner_.size(); ++l)
    same = owner_[l].size() == static_cast<size_t>(lp.weights[l]->size());
  if (!same) throw std::runtime_error("packnet: the masks are shaped for another learner");
  stage_ = stage;
  phase_ = phase;
  weight_snapshot_.clear();
  bias_snapshot_.clear();
  for (const nn::Param<float>* w : lp.weights) weight_snapshot_.push_back(w->value);
  for (const nn::Param<float>* b : lp.biases) bias_snapshot_.push_back(b->value);
}

void PackNetMasks::keep_frozen(Learner& learner) const {
  const LayerParams lp = layer_params(learner);
  for (size_t l = 0; l < lp.weights.size(); ++l) {
    float* w = lp.weights[l]->value.data();
    const float* snap = weight_snapshot_[l].data();
    const std::vector<std::uint8_t>& own = owner_[l];
    for (size_t j = 0; j < own.size(); ++j)
      if (!trainable(own[j])) w[j] = snap[j];
    if (stage_ > 0) lp.biases[l]->value = bias_snapshot_[l];  // biases train at the first stage only
  }
}

void PackNetMasks::prune(Learner& learner, int stage, double fraction) {
  if (!(fraction >= 0 && fraction <= 1)) throw std::runtime_error("packnet: prune fraction outside [0, 1]");
  const LayerParams lp = layer_params(learner);
  for (size_t l = 0; l < lp.weights.size(); ++l) {
    float* w = lp.weights[l]->value.data();
    std::vector<std::uint8_t>& own = owner_[l];
    std::vector<std::size_t> free;
    for (std::size_t j = 0; j < own.size(); ++j)
      if (own[j] == kUnownedWeight) free.push_back(j);
    const auto pruned = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(free.size())));
    // The k smallest |w|, ties by position: the same cut on every machine.
    std::stable_sort(free.begin(), free.end(),
                     [&](std::size_t a, std::size_t b) { return std::fabs(w[a]) < std::fabs(w[b]); });
    for (std::size_t i = 0; i < free.size(); ++i) {
      if (i < pruned)
        w[free[i]] = 0.0f;
      else
        own[free[i]] = static_cast<std::uint8_t>(stage);
    }
  }
}

void PackNetMasks::finish_stage(int stage, int own_task, int num_tasks) {
  task_limit_.resize(static_cast<size_t>(num_tasks), -1);
  task_learnt_.resize(static_cast<size_t>(num_tasks), 0);
  for (int k = 0; k < num_tasks; ++k) {
    const bool own = own_task < 0 || k == own_task;
    if (own || !task_learnt_[static_cast<size_t>(k)]) task_limit_[static_cast<size_t>(k)] = stage;
    if (own_task >= 0 && k == own_task) task_learnt_[static_cast<size_t>(k)] = 1;
  }
}

PolicyMasks PackNetMasks::policy_masks() const {
  PolicyMasks m;
  if (task_limit_.empty()) return m;
  for (const std::vector<std::uint8_t>& o : owner_) m.layer_owner.push_back(o.data());
  for (int limit : task_limit_) m.task_owner_limit.push_back(std::max(0, limit));
  return m;
}

double PackNetMasks::owned_share(int stage) const {
  double owned = 0, all = 0;
  for (const std::vector<std::uint8_t>& o : owner_) {
    owned += static_cast<double>(std::count(o.begin(), o.end(), static_cast<std::uint8_t>(stage)));
    all += static_cast<double>(o.size());
  }
  return all > 0 ? owned / all : 0.0;
}

std::vector<ModelState> PackNetMasks::save_state() const {
  ModelState owners;
  owners.name = "packnet/owner";
  for (size_t l = 0; l < owner_.size(); ++l) {
    TensorData t;
    t.name = names_[l];
    t.rows = 1;
    t.cols = static_cast<int>(owner_[l].size());
    t.data.assign(owner_[l].begin(), owner_[l].end());  // bytes as floats: exact
    owners.params.push_back(std::move(t));
  }
  ModelState tasks;
  tasks.name = "packnet/tasks";
  TensorData limit{"task_owner_limit", 1, static_cast<int>(task_limit_.size()), {}};
  limit.data.assign(task_limit_.begin(), task_limit_.end());
  TensorData learnt{"task_learnt", 1, static_cast<int>(task_learnt_.size()), {}};
  learnt.data.assign(task_learnt_.begin(), task_learnt_.end());
  tasks.params = {limit, learnt};
  return {owners, tasks};
}

void PackNetMasks::load_state(const std::vector<ModelState>& models, const std::string& source) {
  const ModelState* owners = nullptr;
  const ModelState* tasks = nullptr;
  for (const ModelState& m : models) {
    if (m.name == "packnet/owner") owners = &m;
    if (m.name == "packnet/tasks") tasks = &m;
  }
  if (!owners || !tasks)
    throw std::runtime_error(source + ": no PackNet masks (packnet/owner, packnet/tasks)");
  auto whole = [&](float v, int low, int high, const std::string& field) {
    if (!(v >= static_cast<float>(low) && v <= static_cast<float>(high)) || v != std::floor(v))
      throw std::runtime_error(source + ": " + field + ": expected an integer in " + std::to_string(low) +
                               " .. " + std::to_string(high));
    return static_cast<int>(v);
  };
  owner_.clear();
  names_.clear();
  for (const TensorData& t : owners->params) {
    std::vector<std::uint8_t> o;
    o.reserve(t.data.size());
    for (float v : t.data)
      o.push_back(static_cast<std::uint8_t>(whole(v, 0, 255, "packnet/owner " + t.name)));
    owner_.push_back(std::move(o));
    names_.push_back(t.name);
  }
  if (tasks->params.size() != 2 || tasks->params[0].data.size() != tasks->params[1].data.size())
    throw std::runtime_error(source + ": packnet/tasks: expected task_owner_limit and task_learnt");
  task_limit_.clear();
  task_learnt_.clear();
  for (float v : tasks->params[0].data)
    task_limit_.push_back(whole(v, -1, kMaxStages - 1, "task_owner_limit"));
  for (float v : tasks->params[1].data) task_learnt_.push_back(whole(v, 0, 1, "task_learnt"));
}

}  // namespace tdgr
