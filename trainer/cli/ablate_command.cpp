// tdgr ablate: a study of several training runs and its table, run as a sweep (trainer/sweep.hpp) under
// --out: OUT/runs/NAME a run, OUT/logs/NAME.log its output, so a study that is stopped resumes where it
// was (finished runs are read back, stopped ones resumed) and `--jobs` runs several at once. All runs
// share one dataset (--data, or one collected into OUT/demos.tdgrd).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "trainer/atomic_file.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/collect.hpp"
#include "trainer/methods/method_registry.hpp"
#include "trainer/metrics.hpp"
#include "trainer/run_metrics.hpp"
#include "trainer/svg.hpp"
#include "trainer/sweep.hpp"
#include "trainer/sweep_runner.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

std::string method_label(const std::string& m) {
  const MethodInfo* info = find_method_info(m);
  return info ? info->label : m;
}

// "ddpm", "ddim:K" -> an axis value setting the sampler's flags; throws for anything else.
json::Value sampler_value(const std::string& spec) {
  if (spec == "ddpm") return json::Value::object({{"--sampler", "ddpm"}});
  if (spec.rfind("ddim:", 0) == 0) {
    const std::string k = spec.substr(5);
    if (!k.empty() && k.find_first_not_of("0123456789") == std::string::npos && k.size() < 7)
      return json::Value::object({{"--sampler", "ddim"}, {"--ddim-steps", std::stoi(k)}});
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
  if (c.learner.first_stage_epochs > 0)
    std::snprintf(first, sizeof first, " (%d at the first)", c.learner.first_stage_epochs);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "learner %d epochs a stage%s, generator %ld steps a stage (+%ld at the first), %d evaluation "
                "episodes a task",
                c.learner.epochs_per_stage, first, c.replay.gen_steps, c.replay.gen_warmup_steps,
                c.eval.episodes);
  return buf;
}

// The paper's table (d) as a picture: success against r, a line per method.
std::string replay_ratio_svg(const std::vector<double>& ratios, const std::vector<std::string>& methods,
                             const std::vector<RunMetrics>& results, const std::string& title,
                             const std::string& note) {
  svg::LineChart c;
  c.title = title;
  c.x_label = "replay ratio r";
  c.y_label = "average success %";
  c.y_min = 0;
  c.y_max = 100;
  for (double r : ratios) c.x_ticks.push_back({r, ratio_label(r)});
  for (size_t k = 0; k < methods.size(); ++k) {
    svg::Series s{method_label(methods[k]), {}, svg::colour(static_cast<int>(k)), ""};
    for (size_t i = 0; i < ratios.size(); ++i)
      s.points.push_back({ratios[i], 100 * results[i * methods.size() + k].summary.average_success});
    c.series.push_back(std::move(s));
  }
  c.notes.push_back(note);
  return svg::render(c);
}

}  // namespace

int run_ablate(const AblateArgs& args) {
  if (args.study != "replay-ratio" && args.study != "sampler")
    throw std::runtime_error("ablate: unknown study '" + args.study + "'; valid: replay-ratio, sampler");
  const SweepLayout layout = SweepLayout::at(args.base.run.out_dir);
  const std::string& out = layout.out;
  const RunConfig base = resolve_run_config(args.base);
  fs::create_directories(out);
  SweepSpec spec;
  spec.preset = args.base.preset;
  const int threads = add_flag_settings(args.base, spec);
  if (base.data.path.empty()) {
    const std::string demos = out + "/demos.tdgrd";
    if (!fs::exists(demos)) {
      std::fprintf(stderr, "tdgr ablate: collecting %d demonstrations per task into %s\n",
                   base.data.demos_per_task, demos.c_str());
      save_dataset(demos, collect_demonstrations(demonstration_options(base), nullptr));
    }
    spec.settings.push_back(make_setting("--data", json::Value(demos), "--data"));
  }

  std::vector<double> ratios;
  std::vector<std::string> methods, samplers;
  if (args.study == "replay-ratio") {
    ratios = args.ratios.empty() ? std::vector<double>{0.5, 0.6, 0.7, 0.8, 0.9} : args.ratios;
    methods = args.methods.empty() ? std::vector<std::string>{"tdgr", "dgr"} : args.methods;
    SweepAxis r{"--replay-ratio", {}}, m{"--method", {}};
    for (double x : ratios)
      r.values.push_back(make_setting("--replay-ratio", json::Value(x), "--ratios").value);
    for (const std::string& x : methods) m.values.push_back(json::Value(x));
    spec.axes = {r, m};
  } else {
    samplers = args.samplers.empty() ? std::vector<std::string>{"ddpm", "ddim:10", "ddim:50", "ddim:100"}
                                     : args.samplers;
    methods = {args.methods.empty() ? "tdgr" : args.methods.front()};
    SweepAxis m{"--method", {json::Value(methods[0])}}, sm{"--sampler", {}};
    for (const std::string& x : samplers) sm.values.push_back(sampler_value(x));
    spec.axes = {m, sm};
  }
  const std::vector<SweepPoint> points = expand_sweep(spec);
  const int jobs = std::min<int>(std::max(1, args.jobs), static_cast<int>(points.size()));
  if (run_sweep_locally(spec, points, layout, own_binary(), jobs, threads_per_run(threads, jobs), stderr) !=
      0)
    throw std::runtime_error("ablate: not every run completed; see " + out +
                             "/logs (the same command resumes)");
  std::vector<RunMetrics> results;
  for (const SweepPoint& p : points) results.push_back(load_run_metrics(layout.run_dir(p)));

  std::string table;
  const std::string header = std::string(choice_name(base.benchmark)) + ", preset " + base.preset +
                             ", seed " + std::to_string(base.seed);
  if (args.study == "replay-ratio") {
    table = "Average success (%) by replay ratio r, " + header + " (the paper's table d)\n" +
            shared_settings(base) + "\n\n| r |";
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
    write_file_atomic(
        out + "/replay-ratio.svg",
        replay_ratio_svg(ratios, methods, results, "Average success by replay ratio (" + header + ")",
                         shared_settings(base)));
  } else {
    table =
        method_label(methods[0]) + " by replay sampler, " + header + "\n" + shared_settings(base) +
        ", replay ratio " + ratio_label(base.replay.ratio) +
        "\n\n| sampler | network evaluations per window | success % | forgetting % | replay s | total s |\n"
        "|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < points.size(); ++i) {
      const RunMetrics& m = results[i];
      const RunConfig& c = points[i].config;
      const int evals = c.replay.sampler == Sampler::DDPM ? c.replay.diffusion_steps : c.replay.ddim_steps;
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %d | %s | %s | %.0f | %.0f |\n", samplers[i].c_str(), evals,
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
