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

#include "tdgr/task_registry.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/figures.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/methods/replay_common.hpp"
#include "trainer/metrics.hpp"
#include "trainer/paper_results.hpp"
#include "trainer/run_config.hpp"
#include "trainer/run_folder.hpp"
#include "trainer/run_metrics.hpp"
#include "trainer/statistics.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

// One number of a row over its seeds, in percent: the mean and the half-width of its two-sided 90 %
// Student-t interval (exact for every number of seeds: trainer/statistics.hpp).
struct Cell {
  std::vector<double> values;  // fractions
  MeanInterval interval() const {
    std::vector<double> pct;
    for (double x : values)
      if (std::isfinite(x)) pct.push_back(100 * x);
    return mean_interval(pct, 0.90);
  }
  std::string text() const {
    const MeanInterval m = interval();
    if (m.n == 0) return "-";
    char buf[48];
    if (m.n == 1)
      std::snprintf(buf, sizeof buf, "%.1f", m.mean);
    else
      std::snprintf(buf, sizeof buf, "%.1f ± %.1f", m.mean, m.half_width);
    return buf;
  }
};

std::string paper_text(const PaperValue& v, const char* plus_minus = "±") {
  if (!std::isfinite(v.mean)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f %s %.1f", v.mean, plus_minus, v.half);
  return buf;
}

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
  c.learner.first_stage_epochs =
      uses_generator(c.method) ? stage_learner_epochs(c, 0) : c.learner.epochs_per_stage;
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

namespace {

// A run's folder name, for labels and file names ("runs/tdgr-s1/" -> "tdgr-s1").
std::string run_name(const std::string& dir) {
  const fs::path p = fs::path(dir).lexically_normal();
  return p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
}

}  // namespace

int run_report(const std::vector<std::string>& runs, const std::string& reference_run,
               const std::string& format, const std::string& memory_svg, const std::string& figures_dir) {
  if (!figures_dir.empty()) {  // every run's pictures, drawn again from its metrics.json
    fs::create_directories(figures_dir);
    for (const std::string& dir : runs) {
      const RunMetrics m = load_run_metrics(dir);
      const std::string base = figures_dir + "/" + run_name(dir) + ".";
      write_file_atomic(base + "success_matrix.svg", success_heatmap_svg(m));
      write_file_atomic(base + "task_success.svg", task_success_svg(m));
      if (const std::string loss = generator_loss_svg(m); !loss.empty())
        write_file_atomic(base + "generator_loss.svg", loss);
    }
  }
  if (format != "markdown" && format != "csv" && format != "latex")
    throw std::runtime_error("--format: unknown format '" + format + "'; valid: markdown, csv, latex");
  if (!memory_svg.empty()) {  // the runs' per-stage memory, labelled by their folders' names
    std::vector<RunMetrics> all;
    std::vector<std::string> labels;
    for (const std::string& dir : runs) {
      all.push_back(load_run_metrics(dir));
      labels.push_back(run_name(dir));
    }
    const std::string svg = stage_memory_svg(all, labels);
    if (svg.empty()) throw std::runtime_error("--memory-svg: no run recorded its memory per stage");
    write_file_atomic(memory_svg, svg);
  }
  const std::vector<double> reference =
      reference_run.empty() ? std::vector<double>{} : load_reference_success(reference_run);
  struct Row {
    std::string base;                       // benchmark, method and (replay runs) ratio and sampler
    std::string benchmark, method, family;  // family: the generator family ("" for none)
    double replay_ratio = std::nan("");     // replay runs' r (NaN: no replay, or no config.json)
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
      const std::string sampler = cfg->replay.generator == GeneratorFamily::Gan ? std::string("GAN")
                                  : cfg->replay.sampler == Sampler::DDPM
                                      ? "DDPM " + std::to_string(cfg->replay.diffusion_steps)
                                      : "DDIM " + std::to_string(cfg->replay.ddim_steps);
      std::snprintf(buf, sizeof buf, " (r %.2f, %s)", cfg->replay.ratio, sampler.c_str());
      base += buf;
    }
    const Settings settings = cfg ? settings_of(*cfg) : Settings{};
    std::string key = base;
    for (const auto& [name, value] : settings) key += "\n" + name + "=" + value;
    if (!rows.count(key)) order.push_back(key);
    Row& r = rows[key];
    r.base = base;
    r.benchmark = m.benchmark;
    r.method = m.method;
    r.family = m.generator;
    if (cfg && uses_generator(cfg->method)) r.replay_ratio = cfg->replay.ratio;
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
  const PaperValue none{std::nan(""), std::nan("")};
  auto paper = [&](const Row& r) { return paper_result(r.benchmark, r.method, r.family, r.replay_ratio); };

  if (format == "csv") {
    std::printf(
        "row,seeds,success,success_half,paper_success,paper_success_half,forward_transfer,"
        "forward_transfer_half,paper_forward_transfer,paper_forward_transfer_half,forgetting,forgetting_half,"
        "paper_forgetting,paper_forgetting_half,wall_s,replay_s,learner_s,generator_s,eval_s,peak_rss_mib,"
        "replay_spread,coverage_over_floor\n");
    auto num = [](double x) { return std::isfinite(x) ? std::to_string(x) : std::string(); };
    for (const std::string& key : order) {
      const Row& r = rows[key];
      const PaperResult* pr = paper(r);
      std::string quoted = label(r);  // CSV: a quote inside a quoted field is doubled
      for (size_t at = 0; (at = quoted.find('"', at)) != std::string::npos; at += 2)
        quoted.insert(at, 1, '"');
      std::string line = "\"" + quoted + "\"," + std::to_string(r.seeds);
      const Cell* cells[] = {&r.sr, &r.ft, &r.f};
      const PaperValue pv[] = {pr ? pr->success : none, pr ? pr->forward_transfer : none,
                               pr ? pr->forgetting : none};
      for (int c = 0; c < 3; ++c) {
        const MeanInterval m = cells[c]->interval();
        line += "," + (m.n ? num(m.mean) : "") + "," + (m.n > 1 ? num(m.half_width) : "") + "," +
                num(pv[c].mean) + "," + num(pv[c].half);
      }
      double rss = 0;
      for (double x : r.rss) rss = std::max(rss, x);
      for (double x :
           {mean(r.wall), mean(r.replay), mean(r.learner), mean(r.generator), mean(r.eval), rss / (1 << 20)})
        line += "," + num(x);
      line += "," + (r.spread.empty() ? "" : num(mean(r.spread))) + "," +
              (r.coverage_ratio.empty() ? "" : num(mean(r.coverage_ratio)));
      std::printf("%s\n", line.c_str());
    }
    return 0;
  }
  if (format == "latex") {
    // The paper's table layout, ours beside its numbers (booktabs).
    std::printf("\\begin{tabular}{l c c c c c c c}\n\\toprule\n");
    std::printf("Method & seeds & Success & (paper) & FT & (paper) & Forgetting & (paper) \\\\\n\\midrule\n");
    auto tex = [](std::string t) {
      const std::string pm = "±";
      for (size_t at; (at = t.find(pm)) != std::string::npos;) t.replace(at, pm.size(), "$\\pm$");
      for (size_t at = 0; (at = t.find('_', at)) != std::string::npos; at += 2) t.replace(at, 1, "\\_");
      return t;
    };
    for (const std::string& key : order) {
      const Row& r = rows[key];
      const PaperResult* pr = paper(r);
      std::printf("%s & %d & %s & %s & %s & %s & %s & %s \\\\\n", tex(label(r)).c_str(), r.seeds,
                  tex(r.sr.text()).c_str(), tex(paper_text(pr ? pr->success : none)).c_str(),
                  tex(r.ft.text()).c_str(), tex(paper_text(pr ? pr->forward_transfer : none)).c_str(),
                  tex(r.f.text()).c_str(), tex(paper_text(pr ? pr->forgetting : none)).c_str());
    }
    std::printf("\\bottomrule\n\\end{tabular}\n");
    return 0;
  }

  std::printf(
      "| benchmark method | seeds | success %% | paper | forward transfer %% | paper | forgetting %% | paper "
      "| "
      "wall time | replay / learner / generator / eval | peak RSS | replay spread | coverage / floor |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& key : order) {
    const Row& r = rows[key];
    const PaperResult* pr = paper(r);
    double wall = 0, rss = 0;
    for (double w : r.wall) wall += w / r.wall.size();
    for (double x : r.rss) rss = std::max(rss, x);
    char fidelity[64] = "- | -";
    if (!r.spread.empty())
      std::snprintf(fidelity, sizeof fidelity, "%.2f | %.2f", mean(r.spread), mean(r.coverage_ratio));
    std::printf(
        "| %s | %d | %s | %s | %s | %s | %s | %s | %.0f s | %.0f / %.0f / %.0f / %.0f s | %.0f MiB | %s |\n",
        label(r).c_str(), r.seeds, r.sr.text().c_str(), paper_text(pr ? pr->success : none).c_str(),
        r.ft.text().c_str(), paper_text(pr ? pr->forward_transfer : none).c_str(), r.f.text().c_str(),
        paper_text(pr ? pr->forgetting : none).c_str(), wall, mean(r.replay), mean(r.learner),
        mean(r.generator), mean(r.eval), rss / (1 << 20), fidelity);
  }
  std::printf(
      "(mean ± half-width of the 90%% Student-t interval over seeds; paper: its table 1, 5 seeds; learner "
      "and generator train at the same time, so the four parts can sum to more than the wall time; replay "
      "spread and coverage / floor: the last stage's replay fidelity, mean over tasks, 1 is real data's)\n");
  if (reference.empty())
    std::printf("(forward transfer needs --reference RUN_DIR of a `--method single` run)\n");
  // Welch's t-test on average success between the rows of one benchmark with 2+ seeds each.
  bool header = false;
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Row& a = rows[order[i]];
      const Row& b = rows[order[j]];
      if (a.benchmark != b.benchmark) continue;
      const WelchTest w = welch_t_test(a.sr.values, b.sr.values);
      if (!w.valid) continue;
      if (!header) std::printf("\nWelch's t-test on average success (two-sided):\n");
      header = true;
      std::printf("- %s vs %s: t %.2f, dof %.1f, p %.3g\n", label(a).c_str(), label(b).c_str(), w.t, w.dof,
                  w.p);
    }
  return 0;
}

}  // namespace tdgr
