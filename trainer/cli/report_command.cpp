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
#include "trainer/run_metrics.hpp"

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

std::vector<Stage> stages_of(const RunMetrics& m) {
  std::vector<Stage> stages;
  const std::vector<std::string>& names = m.stages;
  for (size_t i = 0; i < names.size(); ++i) {
    const TaskEntry* e = find_task(names[i]);
    Stage s;
    s.name = names[i];
    s.own_task = (e && m.benchmark != "bb10") ? e->info.index : -1;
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
// checkpoints kept,
// data's path (its checksum stays), the preset's name (its values stay), the reference run and the
// version. Values that mean the same are written the same: --first-stage-epochs 0 is --epochs, and a
// method without a generator has no replay settings, and a method has no other method's own section
// (MethodInfo::settings_section: oEWC's "ewc", PackNet's "packnet").
Settings settings_of(RunConfig c) {
  c.first_stage_epochs = uses_generator(c.method) ? stage_learner_epochs(c, 0) : c.epochs_per_stage;
  const json::Value v = to_json(c);
  Settings all, kept;
  flatten(v, "", all);
  for (auto& [key, value] : all) {
    const bool replay = key.rfind("replay.", 0) == 0;
    const std::string section = key.substr(0, key.find('.'));
    const char* own = method_info(c.method).settings_section;
    const bool others = is_method_section(section) && !(own && section == own);
    if (key == "seed" || key == "threads" || key == "keep_checkpoints" || key == "data.path" ||
        key == "preset" || key == "reference_run" || key.rfind("version.", 0) == 0 ||
        (replay && !uses_generator(c.method)) || others)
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
    const RunMetrics m = load_run_metrics(dir);
    if (!m.complete) throw std::runtime_error(dir + "/metrics.json: the run is not complete");
    // Recomputed: the report's reference run may differ from the run's own.
    const ContinualMetrics cm =
        compute_metrics(stages_of(m), m.success_matrix, reference, method_info(m.method).single_task);
    // The label names the replay ratio and sampler of generative replay runs (the ablations' axes).
    std::string base = m.benchmark + " " + m.method;
    std::optional<RunConfig> cfg;  // none for a run without config.json
    if (fs::exists(folder.config_path())) cfg = config_from_json(json::parse_file(folder.config_path()));
    if (cfg && uses_generator(cfg->method)) {
      char buf[96];
      const std::string sampler = cfg->generator == "gan"  ? std::string("GAN")
                                  : cfg->sampler == "ddpm" ? "DDPM " + std::to_string(cfg->diffusion_steps)
                                                           : "DDIM " + std::to_string(cfg->ddim_steps);
      std::snprintf(buf, sizeof buf, " (r %.2f, %s)", cfg->replay_ratio, sampler.c_str());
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
    r.wall.push_back(m.timing.total);
    r.replay.push_back(m.timing.replay);
    r.learner.push_back(m.timing.learner);
    r.generator.push_back(m.timing.generator);
    r.eval.push_back(m.timing.eval);
    r.rss.push_back(static_cast<double>(m.peak_rss_bytes()));
    if (m.replay_fidelity && !m.replay_fidelity->empty()) {
      double sp = 0, cov = 0;
      int n = 0;
      for (const TaskFidelity& f : m.replay_fidelity->back()) {
        sp += f.spread_ratio;
        cov += f.coverage / f.coverage_floor;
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
