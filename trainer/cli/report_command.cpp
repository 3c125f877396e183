// tdgr report: the paper's table (average success, forward transfer, forgetting) from finished runs,
// one row for each configuration, as mean ± half-width of a 90% confidence interval (Student's t)
// over its seeds; wall time and peak memory beside them. Forward transfer is recomputed from each
// run's success matrix with the given single-task reference run.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

#include "runtime/task_registry.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/metrics.hpp"
#include "trainer/run_config.hpp"
#include "trainer/run_folder.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

// Two-sided 90% Student's t quantiles (0.95) for 1..10 degrees of freedom; 1.645 beyond.
double t90(int dof) {
  static const double q[] = {6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812};
  return dof >= 1 && dof <= 10 ? q[dof - 1] : 1.645;
}

struct Cell {
  std::vector<double> values;
  std::string text() const {
    std::vector<double> v;
    for (double x : values)
      if (std::isfinite(x)) v.push_back(100 * x);
    if (v.empty()) return "-";
    double mean = 0;
    for (double x : v) mean += x;
    mean /= v.size();
    char buf[48];
    if (v.size() == 1) {
      std::snprintf(buf, sizeof buf, "%.1f", mean);
      return buf;
    }
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean);
    const double half = t90(static_cast<int>(v.size()) - 1) * std::sqrt(var / (v.size() - 1) / v.size());
    std::snprintf(buf, sizeof buf, "%.1f ± %.1f", mean, half);
    return buf;
  }
};

std::vector<Stage> stages_of(const json::Value& m) {
  std::vector<Stage> stages;
  const auto& names = m.at("stages").as_array();
  for (size_t i = 0; i < names.size(); ++i) {
    const TaskEntry* e = find_task(names[i].as_string());
    Stage s;
    s.name = names[i].as_string();
    s.own_task = (e && m.at("benchmark").as_string() != "bb10") ? e->info.index : -1;
    s.pass = static_cast<int>(i / kNumTasks);
    stages.push_back(s);
  }
  return stages;
}

using Settings = std::vector<std::pair<std::string, std::string>>;  // "learner.lr" -> "0.0001"

void flatten(const json::Value& v, const std::string& prefix, Settings& out) {
  if (!v.is_object()) {
    out.emplace_back(prefix, json::dump(v, 0));
    return;
  }
  for (const json::Member& m : v.as_object())
    flatten(m.second, prefix.empty() ? m.first : prefix + "." + m.first, out);
}

// What decides a run's result, from its config.json: everything but the seed (the seeds of one
// configuration are a row's samples), the thread count (results are bit-identical across it), the
// data's path (its checksum stays), the preset's name (its values stay), the reference run and the
// version. Values that mean the same are written the same: --first-stage-epochs 0 is --epochs, and a
// method without a generator has no replay settings.
Settings settings_of(RunConfig c) {
  c.first_stage_epochs = uses_generator(c.method) ? stage_learner_epochs(c, 0) : c.epochs_per_stage;
  const json::Value v = to_json(c);
  Settings all, kept;
  flatten(v, "", all);
  for (auto& [key, value] : all) {
    const bool replay = key.rfind("replay.", 0) == 0;
    if (key == "seed" || key == "threads" || key == "data.path" || key == "preset" ||
        key == "reference_run" || key.rfind("version.", 0) == 0 || (replay && !uses_generator(c.method)))
      continue;
    kept.emplace_back(key, value);
  }
  return kept;
}

const std::string* find_setting(const Settings& s, const std::string& key) {
  for (const auto& kv : s)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

}  // namespace

int run_report(const std::vector<std::string>& runs, const std::string& reference_run) {
  const std::vector<double> reference =
      reference_run.empty() ? std::vector<double>{} : load_reference_success(reference_run);
  struct Row {
    std::string base;  // benchmark, method and (replay runs) ratio and sampler
    Settings settings;
    Cell sr, ft, f;
    std::vector<double> wall, rss, replay, learner, generator, eval;
    std::vector<double> spread, coverage_ratio;        // the last stage's replay fidelity, mean over tasks
    std::map<std::uint64_t, std::string> run_of_seed;  // a seed counted twice would narrow the interval
    int seeds = 0;
  };
  std::map<std::string, Row> rows;
  std::vector<std::string> order;
  for (const std::string& dir : runs) {
    const RunFolder folder(dir);
    const json::Value m = json::parse_file(folder.metrics_path());
    if (!m.at("complete").as_bool()) throw std::runtime_error(dir + "/metrics.json: the run is not complete");
    SuccessMatrix matrix;
    for (const json::Value& row : m.at("success_matrix").as_array()) {
      std::vector<double> r;
      for (const json::Value& x : row.as_array()) r.push_back(x.is_null() ? NAN : x.as_double());
      matrix.push_back(r);
    }
    const std::string method = m.at("method").as_string();
    const ContinualMetrics cm =
        compute_metrics(stages_of(m), matrix, reference, method_info(method).single_task);
    // The label names the replay ratio and sampler of generative replay runs (the ablations' axes).
    std::string base = m.at("benchmark").as_string() + " " + method;
    std::optional<RunConfig> cfg;  // none for a run without config.json
    if (fs::exists(folder.config_path())) cfg = config_from_json(json::parse_file(folder.config_path()));
    if (cfg && uses_generator(cfg->method)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " (r %.2f, %s)", cfg->replay_ratio,
                    cfg->sampler == "ddpm" ? ("DDPM " + std::to_string(cfg->diffusion_steps)).c_str()
                                           : ("DDIM " + std::to_string(cfg->ddim_steps)).c_str());
      base += buf;
    }
    const Settings settings = cfg ? settings_of(*cfg) : Settings{};
    std::string key = base;
    for (const auto& [name, value] : settings) key += "\n" + name + "=" + value;
    if (!rows.count(key)) order.push_back(key);
    Row& r = rows[key];
    r.base = base;
    r.settings = settings;
    if (cfg) {
      const auto [it, fresh] = r.run_of_seed.emplace(cfg->seed, dir);
      if (!fresh)
        throw std::runtime_error(dir + ": the same configuration and seed (" + std::to_string(cfg->seed) +
                                 ") as " + it->second + "; give each seed once");
    }
    r.sr.values.push_back(cm.average_success);
    r.ft.values.push_back(cm.forward_transfer);
    r.f.values.push_back(cm.forgetting);
    const json::Value& t = m.at("timing_s");
    r.wall.push_back(t.at("total").as_double());
    r.replay.push_back(t.at("replay").as_double());
    r.learner.push_back(t.at("learner").as_double());
    r.generator.push_back(t.at("generator").as_double());
    r.eval.push_back(t.at("eval").as_double());
    r.rss.push_back(m.at("peak_rss_bytes").as_double());
    if (const json::Value* fid = m.find("replay_fidelity"); fid && fid->is_array() && fid->size() > 0) {
      double sp = 0, cov = 0;
      int n = 0;
      for (const auto& [task, f] : fid->at(fid->size() - 1).as_object()) {
        sp += f.at("spread_ratio").as_double();
        cov += f.at("coverage").as_double() / f.at("coverage_floor").as_double();
        ++n;
      }
      if (n) {
        r.spread.push_back(sp / n);
        r.coverage_ratio.push_back(cov / n);
      }
    }
    ++r.seeds;
  }
  std::printf(
      "| benchmark method | seeds | success %% | forward transfer %% | forgetting %% | wall time | replay / "
      "learner / generator / eval | peak RSS | replay spread | coverage / floor |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  auto mean = [](const std::vector<double>& v) {
    double a = 0;
    for (double x : v) a += x / v.size();
    return a;
  };
  // Rows that share a label add the settings in which they differ from one another (by their last
  // name: epochs_per_stage, gen_steps, episodes).
  auto label = [&](const Row& row) {
    std::string extra;
    for (const auto& [name, value] : row.settings) {
      bool differs = false;
      for (const auto& [k, other] : rows) {
        if (&other == &row || other.base != row.base) continue;
        const std::string* v = find_setting(other.settings, name);
        differs = differs || !v || *v != value;
      }
      if (differs) extra += (extra.empty() ? "" : ", ") + name.substr(name.rfind('.') + 1) + " " + value;
    }
    return extra.empty() ? row.base : row.base + " [" + extra + "]";
  };
  for (const std::string& key : order) {
    const Row& r = rows[key];
    double wall = 0, rss = 0;
    for (double w : r.wall) wall += w / r.wall.size();
    for (double x : r.rss) rss = std::max(rss, x);
    char fidelity[64] = "- | -";
    if (!r.spread.empty())
      std::snprintf(fidelity, sizeof fidelity, "%.2f | %.2f", mean(r.spread), mean(r.coverage_ratio));
    std::printf("| %s | %d | %s | %s | %s | %.0f s | %.0f / %.0f / %.0f / %.0f s | %.0f MiB | %s |\n",
                label(r).c_str(), r.seeds, r.sr.text().c_str(), r.ft.text().c_str(), r.f.text().c_str(), wall,
                mean(r.replay), mean(r.learner), mean(r.generator), mean(r.eval), rss / (1 << 20), fidelity);
  }
  std::printf(
      "(learner and generator train at the same time, so the four parts can sum to more than the "
      "wall time; replay spread and coverage / floor: the last stage's replay fidelity, mean over tasks, "
      "1 is real data's)\n");
  if (reference.empty())
    std::printf("(forward transfer needs --reference RUN_DIR of a `--method single` run)\n");
  return 0;
}

}  // namespace tdgr
