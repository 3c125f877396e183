#include "trainer/regularizers/ewc_penalty.hpp"

#include <algorithm>
#include <stdexcept>

namespace tdgr {

namespace {

nn::ParamList<float> as_list(std::vector<nn::Param<float>>& v) {
  nn::ParamList<float> list;
  for (nn::Param<float>& p : v) list.push_back(&p);
  return list;
}

// Tensors shaped and named as the learner's, zero.
std::vector<nn::Param<float>> shaped_like(Learner& learner) {
  std::vector<nn::Param<float>> out;
  for (const nn::Param<float>* p : learner.params()) {
    nn::Param<float> q;
    q.name = p->name;
    q.resize(p->value.rows(), p->value.cols());
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace

std::vector<nn::Matrix<float>> empirical_fisher(Learner& learner, const SampleSet& data, int batch_size) {
  if (batch_size <= 0) throw std::runtime_error("ewc: batch size must be positive");
  const nn::ParamList<float> params = learner.params();
  std::vector<nn::Matrix<double>> sum;  // double: hundreds of minibatches of small squares
  for (const nn::Param<float>* p : params)
    sum.push_back(nn::Matrix<double>::Zero(p->value.rows(), p->value.cols()));
  const Eigen::Index n = data.size();
  nn::Matrix<float> xb, yb;
  long batches = 0;
  for (Eigen::Index start = 0; start < n; start += batch_size) {
    const Eigen::Index b = std::min<Eigen::Index>(batch_size, n - start);
    xb = data.inputs.middleRows(start, b);
    yb = data.targets.middleRows(start, b);
    learner.compute_gradients(xb, yb);
    for (size_t i = 0; i < params.size(); ++i)
      sum[i] += params[i]->grad.cast<double>().array().square().matrix();
    ++batches;
  }
  std::vector<nn::Matrix<float>> fisher;
  for (const nn::Matrix<double>& s : sum)
    fisher.push_back((s / static_cast<double>(std::max(1L, batches))).cast<float>());
  return fisher;
}

void EwcPenalty::consolidate(Learner& learner, const SampleSet& data, int batch_size, double gamma) {
  const std::vector<nn::Matrix<float>> stage = empirical_fisher(learner, data, batch_size);
  if (fisher_.empty()) fisher_ = shaped_like(learner);
  anchor_ = shaped_like(learner);
  const nn::ParamList<float> params = learner.params();
  for (size_t i = 0; i < params.size(); ++i) {
    fisher_[i].value = (static_cast<float>(gamma) * fisher_[i].value + stage[i]).eval();
    anchor_[i].value = params[i]->value;
  }
}

void EwcPenalty::check_shapes(Learner& learner) const {
  const nn::ParamList<float> params = learner.params();
  bool same = fisher_.size() == params.size() && anchor_.size() == params.size();
  for (size_t i = 0; same && i < params.size(); ++i)
    same = fisher_[i].value.rows() == params[i]->value.rows() &&
           fisher_[i].value.cols() == params[i]->value.cols() &&
           anchor_[i].value.rows() == params[i]->value.rows() &&
           anchor_[i].value.cols() == params[i]->value.cols();
  if (!same) throw std::runtime_error("ewc: the Fisher and anchor tensors are not the learner's shapes");
}

double EwcPenalty::value(Learner& learner, double lambda) const {
  if (!active()) return 0;
  check_shapes(learner);
  const nn::ParamList<float> params = learner.params();
  double sum = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    const auto d = (params[i]->value - anchor_[i].value).array().cast<double>();
    sum += (fisher_[i].value.array().cast<double>() * d.square()).sum();
  }
  return lambda * sum;
}

double EwcPenalty::add_gradient(Learner& learner, double lambda) const {
  if (!active()) return 0;
  check_shapes(learner);
  const nn::ParamList<float> params = learner.params();
  const float two_lambda = static_cast<float>(2 * lambda);
  double sum = 0;  // the value, in the same pass (value()'s arithmetic)
  for (size_t i = 0; i < params.size(); ++i) {
    const auto d = (params[i]->value - anchor_[i].value).array();
    const auto f = fisher_[i].value.array();
    params[i]->grad.array() += two_lambda * f * d;
    sum += (f.cast<double>() * d.cast<double>().square()).sum();
  }
  return lambda * sum;
}

std::vector<ModelState> EwcPenalty::save_state() const {
  if (!active()) return {};
  auto f = fisher_, a = anchor_;
  return {capture_model("ewc/fisher", as_list(f), nullptr), capture_model("ewc/anchor", as_list(a), nullptr)};
}

void EwcPenalty::load_state(const std::vector<ModelState>& models, const std::string& source) {
  for (const ModelState& m : models) {
    if (m.name != "ewc/fisher" && m.name != "ewc/anchor") continue;
    std::vector<nn::Param<float>>& into = m.name == "ewc/fisher" ? fisher_ : anchor_;
    into.clear();
    for (const TensorData& t : m.params) {
      if (t.rows < 0 || t.cols < 0 ||
          t.data.size() != static_cast<size_t>(t.rows) * static_cast<size_t>(t.cols))
        throw std::runtime_error(source + ": " + m.name + "/" + t.name + ": data does not match its shape");
      nn::Param<float> p;
      p.name = t.name;
      p.resize(t.rows, t.cols);
      std::copy(t.data.begin(), t.data.end(), p.value.data());
      into.push_back(std::move(p));
    }
  }
  if (fisher_.empty() != anchor_.empty())
    throw std::runtime_error(source + ": an oEWC checkpoint needs both ewc/fisher and ewc/anchor");
}

}  // namespace tdgr
