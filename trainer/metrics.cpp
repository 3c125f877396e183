#include "trainer/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "tdgr/task.hpp"
#include "tdgr/task_registry.hpp"

namespace tdgr {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of_finite(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : kNaN;
}
}  // namespace

ContinualMetrics compute_metrics(const std::vector<Stage>& stages, const SuccessMatrix& matrix,
                                 const std::vector<double>& reference, bool single_task_method) {
  ContinualMetrics m;
  m.final_success.assign(kNumTasks, kNaN);
  m.after_own_stage.assign(kNumTasks, {});
  m.task_forgetting.assign(kNumTasks, kNaN);
  m.task_forward_transfer.assign(kNumTasks, kNaN);
  m.task_forward_transfer_fixed.assign(kNumTasks, kNaN);
  if (matrix.empty()) {
    m.average_success = m.forgetting = m.forward_transfer = m.forward_transfer_fixed_reference = kNaN;
    return m;
  }
  const size_t done = matrix.size();
  const std::vector<double>& last = matrix.back();
  std::vector<std::vector<double>> forget(kNumTasks), ft(kNumTasks), ft_fixed(kNumTasks);
  for (size_t t = 0; t < done; ++t) {
    const int i = stages[t].own_task;
    if (i < 0) continue;
    const double own = matrix[t][i];
    m.after_own_stage[i].push_back(own);
    if (single_task_method) {
      m.final_success[i] = own;  // each task's own fresh learner
      continue;
    }
    forget[i].push_back(own - last[i]);
    const double before = t == 0 ? 0.0 : matrix[t - 1][i];
    const double d = 0.5 * (own + before);
    if (!reference.empty()) {
      const double d_ref = 0.5 * reference[i];
      ft[i].push_back((d - d_ref) / (1.0 - d_ref));
    }
    // The reference code: "before" is 0 at the first task of every pass, reference fixed at 0.5.
    const bool first_of_pass = t == 0 || stages[t - 1].pass != stages[t].pass;
    const double d_code = 0.5 * (own + (first_of_pass ? 0.0 : matrix[t - 1][i]));
    ft_fixed[i].push_back((d_code - 0.5) / 0.5);
  }
  if (!single_task_method)
    for (int i = 0; i < kNumTasks; ++i) m.final_success[i] = last[i];
  const bool defined = !single_task_method && stages.front().own_task >= 0;  // not bb10 or multitask
  for (int i = 0; i < kNumTasks; ++i) {
    if (!defined) continue;
    m.task_forgetting[i] = mean_of_finite(forget[i]);
    m.task_forward_transfer[i] = mean_of_finite(ft[i]);
    m.task_forward_transfer_fixed[i] = mean_of_finite(ft_fixed[i]);
  }
  m.average_success = mean_of_finite(m.final_success);
  // Forgetting and transfer are averages over the tasks whose own stage has run.
  m.forgetting = defined ? mean_of_finite(m.task_forgetting) : kNaN;
  m.forward_transfer = defined && !reference.empty() ? mean_of_finite(m.task_forward_transfer) : kNaN;
  m.forward_transfer_fixed_reference = defined ? mean_of_finite(m.task_forward_transfer_fixed) : kNaN;
  return m;
}

json::Value metrics_to_json(const ContinualMetrics& m) {
  json::Value v;
  v.set("average_success", m.average_success);
  v.set("forgetting", m.forgetting);
  v.set("forward_transfer", m.forward_transfer);
  v.set("forward_transfer_fixed_reference", m.forward_transfer_fixed_reference);
  json::Value per;
  for (int i = 0; i < kNumTasks; ++i) {
    json::Value t;
    t.set("final", m.final_success[i]);
    t.set("after_own_stage", m.after_own_stage[i]);
    t.set("forgetting", m.task_forgetting[i]);
    t.set("forward_transfer", m.task_forward_transfer[i]);
    t.set("forward_transfer_fixed_reference", m.task_forward_transfer_fixed[i]);
    per.set(task_entry(i).info.name, t);
  }
  v.set("per_task", per);
  return v;
}

double number_or_nan(const json::Value& v) { return v.is_null() ? kNaN : v.as_double(); }

std::vector<double> numbers_or_nan(const json::Value& array) {
  std::vector<double> out;
  for (const json::Value& x : array.as_array()) out.push_back(number_or_nan(x));
  return out;
}

ContinualMetrics metrics_from_json(const json::Value& v) {
  ContinualMetrics m;
  auto read = [](const json::Value& obj, const char* key) {
    const json::Value* x = obj.find(key);
    return x ? number_or_nan(*x) : kNaN;
  };
  m.average_success = read(v, "average_success");
  m.forgetting = read(v, "forgetting");
  m.forward_transfer = read(v, "forward_transfer");
  m.forward_transfer_fixed_reference = read(v, "forward_transfer_fixed_reference");
  m.final_success.assign(kNumTasks, kNaN);
  m.after_own_stage.assign(kNumTasks, {});
  m.task_forgetting.assign(kNumTasks, kNaN);
  m.task_forward_transfer.assign(kNumTasks, kNaN);
  m.task_forward_transfer_fixed.assign(kNumTasks, kNaN);
  const json::Value* per = v.find("per_task");
  if (!per) return m;
  for (int i = 0; i < kNumTasks; ++i) {
    const json::Value* t = per->find(task_entry(i).info.name);
    if (!t) continue;
    m.final_success[i] = read(*t, "final");
    if (const json::Value* own = t->find("after_own_stage")) m.after_own_stage[i] = numbers_or_nan(*own);
    m.task_forgetting[i] = read(*t, "forgetting");
    m.task_forward_transfer[i] = read(*t, "forward_transfer");
    m.task_forward_transfer_fixed[i] = read(*t, "forward_transfer_fixed_reference");
  }
  return m;
}

std::string percent_text(double share) {
  if (!std::isfinite(share)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100 * share);
  return buf;
}

}  // namespace tdgr
