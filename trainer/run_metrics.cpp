#include "trainer/run_metrics.hpp"

#include <algorithm>
#include <stdexcept>

#include "tdgr/task_registry.hpp"
#include "trainer/run_folder.hpp"

namespace tdgr {

namespace {

json::Value matrix_to_json(const SuccessMatrix& rows) {
  json::Value v = json::Value::array();
  for (const std::vector<double>& r : rows) v.push_back(r);
  return v;
}

SuccessMatrix matrix_from_json(const json::Value& v) {
  SuccessMatrix rows;
  for (const json::Value& r : v.as_array()) rows.push_back(numbers_or_nan(r));
  return rows;
}

std::vector<std::string> strings_from_json(const json::Value& v) {
  std::vector<std::string> out;
  for (const json::Value& x : v.as_array()) out.push_back(x.as_string());
  return out;
}

json::Value optional_string(const std::string& s) { return s.empty() ? json::Value() : json::Value(s); }

std::string string_or_empty(const json::Value* v) { return v && !v->is_null() ? v->as_string() : ""; }

}  // namespace

long long RunMetrics::peak_rss_bytes() const {
  long long peak = 0;
  for (long long r : per_stage_peak_rss_bytes) peak = std::max(peak, r);
  return peak;
}

json::Value to_json(const RunMetrics& m) {
  json::Value v;
  v.set("benchmark", m.benchmark);
  v.set("method", m.method);
  v.set("generator", optional_string(m.generator));
  v.set("preset", m.preset);
  v.set("seed", m.seed);
  v.set("complete", m.complete);
  v.set("tasks", m.tasks);
  v.set("stages", m.stages);
  v.set("stages_done", m.stages_done());
  v.set("episodes_per_task", m.episodes_per_task);
  v.set("success_matrix", matrix_to_json(m.success_matrix));
  const json::Value summary = metrics_to_json(m.summary);  // named: a temporary would die before the loop
  for (const auto& [key, value] : summary.as_object()) v.set(key, value);
  v.set("reference_run", optional_string(m.reference_run));
  v.set("generator_loss_matrix",
        m.generator_loss_matrix ? matrix_to_json(*m.generator_loss_matrix) : json::Value());
  json::Value fidelity;  // null unless measured
  if (m.replay_fidelity) {
    fidelity = json::Value::array();
    for (const StageFidelity& stage : *m.replay_fidelity) fidelity.push_back(stage_fidelity_to_json(stage));
  }
  v.set("replay_fidelity", fidelity);
  json::Value timing;
  timing.set("replay", m.timing.replay);
  timing.set("learner", m.timing.learner);
  timing.set("generator", m.timing.generator);
  timing.set("eval", m.timing.eval);
  timing.set("total", m.timing.total);
  v.set("timing_s", timing);
  v.set("peak_rss_bytes", m.peak_rss_bytes());
  v.set("per_stage_peak_rss_bytes", m.per_stage_peak_rss_bytes);
  v.set("per_stage_learning_peak_rss_bytes", m.per_stage_learning_peak_rss_bytes);
  v.set("per_stage_start_rss_bytes", m.per_stage_start_rss_bytes);
  v.set("binary", m.binary);
  return v;
}

json::Value stage_fidelity_to_json(const StageFidelity& stage) {
  json::Value per = json::Value::object({});  // {} for a stage that measured nothing, not null
  for (const TaskFidelity& tf : stage) per.set(task_entry(tf.task).info.name, fidelity_to_json(tf));
  return per;
}

RunMetrics run_metrics_from_json(const json::Value& v) {
  RunMetrics m;
  m.benchmark = v.at("benchmark").as_string();
  m.method = v.at("method").as_string();
  m.generator = string_or_empty(v.find("generator"));
  m.preset = v.at("preset").as_string();
  m.seed = v.at("seed").as_uint64();
  m.complete = v.at("complete").as_bool();
  m.tasks = strings_from_json(v.at("tasks"));
  m.stages = strings_from_json(v.at("stages"));
  m.episodes_per_task = static_cast<int>(v.at("episodes_per_task").as_int());
  m.success_matrix = matrix_from_json(v.at("success_matrix"));
  m.summary = metrics_from_json(v);
  m.reference_run = string_or_empty(v.find("reference_run"));
  if (const json::Value* g = v.find("generator_loss_matrix"); g && !g->is_null())
    m.generator_loss_matrix = matrix_from_json(*g);
  if (const json::Value* f = v.find("replay_fidelity"); f && !f->is_null()) {
    m.replay_fidelity.emplace();
    for (const json::Value& stage : f->as_array()) {
      StageFidelity row;
      for (const auto& [name, tf] : stage.as_object()) {
        const TaskEntry* task = find_task(name);
        if (!task) throw std::runtime_error(stage.where() + ": no task named '" + name + "'");
        row.push_back(fidelity_from_json(tf, task->info.index));
      }
      m.replay_fidelity->push_back(std::move(row));
    }
  }
  const json::Value& t = v.at("timing_s");
  m.timing.replay = t.at("replay").as_double();
  m.timing.learner = t.at("learner").as_double();
  m.timing.generator = t.at("generator").as_double();
  m.timing.eval = t.at("eval").as_double();
  m.timing.total = t.at("total").as_double();
  if (const json::Value* r = v.find("per_stage_learning_peak_rss_bytes"))
    for (const json::Value& x : r->as_array()) m.per_stage_learning_peak_rss_bytes.push_back(x.as_int());
  if (const json::Value* r = v.find("per_stage_start_rss_bytes"))
    for (const json::Value& x : r->as_array()) m.per_stage_start_rss_bytes.push_back(x.as_int());
  if (const json::Value* r = v.find("per_stage_peak_rss_bytes"))
    for (const json::Value& x : r->as_array()) m.per_stage_peak_rss_bytes.push_back(x.as_int());
  if (m.per_stage_peak_rss_bytes.empty() && v.contains("peak_rss_bytes"))  // a file without the stages'
    m.per_stage_peak_rss_bytes.push_back(v.at("peak_rss_bytes").as_int());
  if (const json::Value* b = v.find("binary")) m.binary = *b;
  return m;
}

RunMetrics load_run_metrics(const std::string& run_dir) {
  return run_metrics_from_json(json::parse_file(RunFolder(run_dir).metrics_path()));
}

}  // namespace tdgr
