// tdgr ablate: a study of several training runs and its table. Each run has its own directory under
// --out, so a study that is stopped resumes where it was: finished runs are read back, stopped ones
// resumed from their newest checkpoint, and the rest started. All runs share one dataset (--data, or
// one collected into OUT/demos.tdgrd).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "trainer/atomic_file.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/collect.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/metrics.hpp"
#include "trainer/run_folder.hpp"
#include "trainer/run_metrics.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

struct Setting {
  std::string name;  // the run's directory under --out
  RunConfig cfg;
};

RunMetrics run_or_reuse(const Setting& s, const std::string& dir, bool quiet) {
  const RunFolder folder(dir);
  if (fs::exists(folder.metrics_path())) {
    RunMetrics m = load_run_metrics(dir);
    if (m.complete) return m;
  }
  RunOptions o;
  o.out_dir = dir;
  o.quiet = quiet;
  o.resume = folder.checkpoint_dir_in_use();
  return run_training(o.resume ? RunConfig{} : s.cfg, o);
}

std::string method_label(const std::string& m) {
  const MethodInfo* info = find_method_info(m);
  return info ? info->label : m;
}

// "ddpm", "ddim:K" -> the config's sampler fields; throws for anything else.
void apply_sampler(const std::string& spec, RunConfig& c) {
  if (spec == "ddpm") {
    c.sampler = "ddpm";
    return;
  }
  if (spec.rfind("ddim:", 0) == 0) {
    try {
      c.ddim_steps = std::stoi(spec.substr(5));
    } catch (const std::exception&) {
      throw std::runtime_error("--samplers: '" + spec + "': expected ddim:K with a whole number K");
    }
    c.sampler = "ddim";
    return;
  }
  throw std::runtime_error("--samplers: unknown sampler '" + spec + "'; expected ddpm or ddim:K");
}

std::string ratio_label(double r) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f", r);
  return buf;
}

// The settings every run of a study shares, for the table's header: a study is often run with a preset's
// values overridden, and its table must say so.
std::string shared_settings(const RunConfig& c) {
  char first[48] = "";
  if (c.first_stage_epochs > 0)
    std::snprintf(first, sizeof first, " (%d at the first)", c.first_stage_epochs);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "learner %d epochs a stage%s, generator %ld steps a stage (+%ld at the first), %d evaluation "
                "episodes a task",
                c.epochs_per_stage, first, c.gen_steps, c.gen_warmup_steps, c.eval_episodes);
  return buf;
}

}  // namespace

int run_ablate(const AblateArgs& args) {
  if (args.study != "replay-ratio" && args.study != "sampler")
    throw std::runtime_error("ablate: unknown study '" + args.study + "'; valid: replay-ratio, sampler");
  const std::string out = args.base.run.out_dir;
  RunConfig base = resolve_run_config(args.base);
  fs::create_directories(out);
  if (base.data_path.empty()) {
    base.data_path = out + "/demos.tdgrd";
    if (!fs::exists(base.data_path)) {
      std::fprintf(stderr, "tdgr ablate: collecting %d demonstrations per task into %s\n",
                   base.demos_per_task, base.data_path.c_str());
      CollectOptions co;
      co.per_task = base.demos_per_task;
      co.seed = base.data_seed;
      co.threads = base.threads;
      save_dataset(base.data_path, collect_demonstrations(co, nullptr));
    }
  }

  std::vector<Setting> settings;
  std::string table;
  if (args.study == "replay-ratio") {
    const std::vector<double> ratios =
        args.ratios.empty() ? std::vector<double>{0.5, 0.6, 0.7, 0.8, 0.9} : args.ratios;
    const std::vector<std::string> methods =
        args.methods.empty() ? std::vector<std::string>{"tdgr", "dgr"} : args.methods;
    for (double r : ratios)
      for (const std::string& m : methods) {
        Setting s;
        s.cfg = base;
        s.cfg.method = m;
        s.cfg.replay_ratio = r;
        s.name = m + "-r" + ratio_label(r);
        validate(s.cfg);
        settings.push_back(s);
      }
    std::vector<RunMetrics> results;
    for (size_t i = 0; i < settings.size(); ++i) {
      std::fprintf(stderr, "tdgr ablate: run %zu/%zu: %s\n", i + 1, settings.size(),
                   settings[i].name.c_str());
      results.push_back(run_or_reuse(settings[i], out + "/" + settings[i].name, args.base.run.quiet));
    }
    table = "Average success (%) by replay ratio r, " + base.benchmark + ", preset " + base.preset +
            ", seed " + std::to_string(base.seed) + " (the paper's table d)\n" + shared_settings(base) +
            "\n\n| r |";
    for (const std::string& m : methods) table += " " + method_label(m) + " |";
    table += "\n|---|";
    for (size_t k = 0; k < methods.size(); ++k) table += "---|";
    table += "\n";
    for (size_t i = 0; i < ratios.size(); ++i) {
      table += "| " + ratio_label(ratios[i]) + " |";
      for (size_t k = 0; k < methods.size(); ++k)
        table += " " + percent_text(results[i * methods.size() + k].summary.average_success) + " |";
      table += "\n";
    }
  } else {
    const std::vector<std::string> samplers =
        args.samplers.empty() ? std::vector<std::string>{"ddpm", "ddim:10", "ddim:50", "ddim:100"}
                              : args.samplers;
    const std::string method = args.methods.empty() ? "tdgr" : args.methods.front();
    for (const std::string& sp : samplers) {
      Setting s;
      s.cfg = base;
      s.cfg.method = method;
      apply_sampler(sp, s.cfg);
      s.name = method + "-" +
               (s.cfg.sampler == "ddpm" ? std::string("ddpm") : "ddim" + std::to_string(s.cfg.ddim_steps));
      validate(s.cfg);
      settings.push_back(s);
    }
    table =
        method_label(method) + " by replay sampler, " + base.benchmark + ", preset " + base.preset +
        ", seed " + std::to_string(base.seed) + "\n" + shared_settings(base) + ", replay ratio " +
        ratio_label(base.replay_ratio) +
        "\n\n| sampler | network evaluations per window | success % | forgetting % | replay s | total s |\n"
        "|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < settings.size(); ++i) {
      std::fprintf(stderr, "tdgr ablate: run %zu/%zu: %s\n", i + 1, settings.size(),
                   settings[i].name.c_str());
      const RunMetrics m = run_or_reuse(settings[i], out + "/" + settings[i].name, args.base.run.quiet);
      const RunConfig& c = settings[i].cfg;
      const int evals = c.sampler == "ddpm" ? c.diffusion_steps : c.ddim_steps;
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %d | %s | %s | %.0f | %.0f |\n", settings[i].name.c_str(), evals,
                    percent_text(m.summary.average_success).c_str(),
                    percent_text(m.summary.forgetting).c_str(), m.timing.replay, m.timing.total);
      table += row;
    }
  }
  std::printf("%s", table.c_str());
  write_file_atomic(out + "/" + args.study + ".md", table);
  return 0;
}

}  // namespace tdgr
