// tdgr: the trainer's command line. One subcommand per job; every error is one line and a non-zero exit.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "tdgr/version.hpp"
#include "trainer/build_info.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/config_fields.hpp"
#include "trainer/export.hpp"

namespace {
int usage_error(const char* what) {
  std::fprintf(stderr, "tdgr: error: %s (see tdgr --help)\n", what);
  return 2;
}

// The flags that set a run's configuration (tdgr train, tdgr ablate); those given are recorded by name.
// Seeds are unsigned 64-bit; checked on the text, because the conversion would wrap "-1" to 2^64 - 1.
const CLI::Validator kUnsigned(
    [](std::string& text) -> std::string {
      const bool digits =
          !text.empty() && text.size() <= 20 && text.find_first_not_of("0123456789") == std::string::npos;
      return digits ? "" : "expected a non-negative integer, found '" + text + "'";
    },
    "UINT");

// One option per row of the field table that has a flag, bound to that field of args.given.
void add_run_flags(CLI::App* app, tdgr::TrainArgs& args, std::vector<CLI::Option*>& flags) {
  for (const tdgr::ConfigField& f : tdgr::config_fields()) {
    if (!f.flag) continue;
    CLI::Option* o = std::visit(
        [&](auto m) -> CLI::Option* {
          using M = decltype(m);
          if constexpr (std::is_same_v<M, tdgr::DerivedValue>) {
            return nullptr;
          } else if constexpr (std::is_same_v<M, tdgr::ChoiceMember>) {
            // the name becomes the enum here; a wrong one is a usage error naming the valid ones
            return app->add_option_function<std::string>(
                f.flag,
                [&args, m](const std::string& name) {
                  try {
                    m.set(args.given, name);
                  } catch (const std::runtime_error& e) {
                    throw CLI::ValidationError(e.what());
                  }
                },
                tdgr::field_help(f));
          } else {
            return app->add_option(f.flag, m.ref(args.given), tdgr::field_help(f));
          }
        },
        f.member);
    if (f.check == tdgr::FlagCheck::unsigned_integer) o->check(kUnsigned);
    if (f.check == tdgr::FlagCheck::thread_count) o->check(CLI::Range(1, 256));
    flags.push_back(o);
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tdgr: continual imitation learning with trajectory-based deep generative replay"};
  app.set_version_flag("--version",
                       tdgr::version_report("tdgr") + "  commit      " + tdgr::git_commit() + "\n");
  app.require_subcommand(1);

  tdgr::CollectArgs collect;
  CLI::App* c = app.add_subcommand("collect", "run the scripted experts and write a demonstration dataset");
  c->add_option("--out", collect.out, "dataset file to write (.tdgrd); required");
  c->add_option("--tasks", collect.options.tasks, "tasks (default: the ten of CW10)")->delimiter(',');
  c->add_option("--per-task", collect.options.per_task, "successful trajectories per task")
      ->check(CLI::Range(1, 100000));
  c->add_option("--max-steps", collect.options.max_steps, "step limit per episode")
      ->check(CLI::Range(1, 100000));
  c->add_option("--seed", collect.options.seed, "collection seed")->check(kUnsigned);
  c->add_option("--threads", collect.options.threads, "worker threads")->check(CLI::Range(1, 256));
  c->add_flag("--raw-actions", collect.raw_actions,
              "store the experts' unclipped actions (as the reference data) instead of clipped to [-1, 1]");
  c->add_option("--reset-obs", collect.reset_obs,
                "first observation's previous frame: fresh (its current frame) or metaworld (the previous "
                "attempt's last, as Meta-World)")
      ->check(CLI::IsMember({"fresh", "metaworld"}))
      ->capture_default_str();

  tdgr::TrainArgs train;
  CLI::App* tr = app.add_subcommand("train", "run the continual-learning protocol and write a run directory");
  std::vector<CLI::Option*> train_flags;
  tr->add_option("--out", train.run.out_dir, "run directory to write (required)");
  tr->add_option("--preset", train.preset, "smoke | quick | default | paper");
  add_run_flags(tr, train, train_flags);
  tr->add_flag("--resume", train.run.resume, "continue the run in --out from its newest checkpoint");
  tr->add_flag("--continue", train.run.continue_run,
               "start the run, or resume it if --out holds a stopped one of this configuration, or read it "
               "back if complete (the same command for every attempt: tdgr sweep's)");
  tr->add_flag("--quiet", train.run.quiet, "no progress line");

  tdgr::AblateArgs ablate;
  CLI::App* ab = app.add_subcommand(
      "ablate",
      "run a study and print its table: replay-ratio (the paper's table d) or sampler (DDIM vs DDPM)");
  std::vector<CLI::Option*> ablate_flags;
  ab->add_option("STUDY", ablate.study, "replay-ratio | sampler")->required();
  ab->add_option("--out", ablate.base.run.out_dir, "directory for the study's runs and table (required)");
  ab->add_option("--preset", ablate.base.preset, "smoke | quick | default | paper");
  ab->add_option("--ratios", ablate.ratios, "replay ratios (replay-ratio)")->delimiter(',');
  ab->add_option("--methods", ablate.methods, "methods (replay-ratio: tdgr,dgr; sampler: tdgr)")
      ->delimiter(',');
  ab->add_option("--samplers", ablate.samplers, "samplers (sampler), e.g. ddpm,ddim:10,ddim:50")
      ->delimiter(',');
  add_run_flags(ab, ablate.base, ablate_flags);
  ab->add_option("--jobs", ablate.jobs, "runs at a time; --threads is split between them")
      ->check(CLI::Range(1, 256));
  ab->add_flag("--quiet", ablate.base.run.quiet, "no progress line");

  tdgr::SweepArgs sweep;
  CLI::App* sw = app.add_subcommand(
      "sweep", "run every combination of a sweep's axes, each in a run folder of its own (local, or Slurm)");
  std::vector<CLI::Option*> sweep_flags;
  sw->add_option("FILE", sweep.file, "sweep file (JSON: preset, settings, axes); optional with --axis");
  sw->add_option("--out", sweep.base.run.out_dir,
                 "directory of the sweep: runs/NAME, logs/NAME.log (required)");
  CLI::Option* sweep_preset =
      sw->add_option("--preset", sweep.base.preset, "smoke | quick | default | paper");
  sw->add_option("--axis", sweep.axes, "FLAG=V1,V2,...: one more axis (after the file's), e.g. seed=1,2,3");
  add_run_flags(sw, sweep.base, sweep_flags);  // every point's settings; --threads: see its help below
  sw->add_option("--jobs", sweep.jobs, "runs at a time, locally; --threads is split between them")
      ->check(CLI::Range(1, 256));
  sw->add_flag("--print-commands", sweep.print_commands,
               "print one shell command per run, for any scheduler");
  sw->add_flag("--slurm", sweep.slurm, "write OUT/sweep.sbatch, a job array of the runs not yet complete");
  sw->add_flag("--submit", sweep.submit, "with --slurm: submit it with sbatch");
  sw->add_option("--time", sweep.time_limit, "with --slurm: each task's time limit (requeued before it)");
  sw->add_option("--partition", sweep.partition, "with --slurm: the partition");
  sw->add_flag("--status", sweep.status, "print each run's state and stop");

  std::vector<std::string> report_runs;
  std::string report_reference;
  CLI::App* rep =
      app.add_subcommand("report", "print the paper's table (SR, FT, F with 90% CIs) for finished runs");
  rep->add_option("RUN", report_runs, "run directories (seeds of a method are grouped)");
  rep->add_option("--reference", report_reference, "a --method single run: the s_ref of forward transfer");
  std::string report_format = "markdown";
  rep->add_option("--format", report_format, "markdown (with Welch's t-tests between rows) | csv | latex");
  std::string report_memory_svg;
  rep->add_option("--memory-svg", report_memory_svg,
                  "also draw the runs' peak memory in each stage into this SVG file");
  std::string report_figures;
  rep->add_option("--figures", report_figures,
                  "also draw each run's success heatmap, per-task success and figure 4 into DIR/RUN.*.svg");

  std::string info_path;
  CLI::App* info = app.add_subcommand("data-info", "verify a dataset file and print what it holds");
  info->add_option("FILE", info_path, "dataset file");
  bool info_compare = false;
  info->add_flag("--compare", info_compare,
                 "per task: episode length, manipulation phase after the grasp and the held grip reading, "
                 "beside the reference data's and Meta-World's original scenes'");
  std::string info_trace;
  info->add_option(
      "--trace", info_trace,
      "print one trajectory step by step (hand, grip, first object, action): TASK or TASK:K, the "
      "task's K-th trajectory (from 0)");

  tdgr::ToyArgs toy;
  CLI::App* ty = app.add_subcommand("toy", "the paper's figure 1: CRIL vs DGR vs t-DGR replay of a 2-D path");
  ty->add_option("--out", toy.out, "directory for toy.svg and toy.json (required)");
  ty->add_option("--seed", toy.options.seed, "experiment seed")->check(kUnsigned);
  ty->add_option("--threads", toy.options.threads, "sampling threads (results do not depend on it)")
      ->check(CLI::Range(1, 256));

  tdgr::ExportOptions exp;
  CLI::App* ex = app.add_subcommand(
      "export", "write a run's policy (policy.tdgrp) and generator (generator.tdgrg) for the runtime");
  ex->add_option("--run", exp.run_dir, "run directory (required)");
  ex->add_option("--stage", exp.stage, "stages done of the checkpoint to export (default: the newest)")
      ->check(CLI::Range(1, 100000));
  ex->add_option("--out", exp.out_dir, "directory for the files (default: RUN/export)");
  ex->add_option(
      "--c-source", exp.c_source_name,
      "also write the policy as C source for flash: OUT/NAME.h (sizes as #defines) and OUT/NAME.c");
  ex->add_flag("--int8", exp.int8,
               "the policy's weights as int8 with a scale per output row (a quarter of the bytes; "
               "schema_version 3; default --out RUN/export-int8)");

  std::string fidelity_run;
  int fidelity_stage = 0;
  CLI::App* fid = app.add_subcommand(
      "fidelity", "measure a run's replay against held-out demonstrations after each stage (tdgr, dgr)");
  fid->add_option("--run", fidelity_run, "run directory (required)");
  fid->add_option("--stage", fidelity_stage, "only the checkpoint after this many stages")
      ->check(CLI::Range(1, 100000));

  // CLI11 reports a misspelt subcommand as "a subcommand is required": name the culprit instead.
  if (argc > 1) {
    const std::string first = argv[1];
    const bool known = first == "-h" || first == "--help" || first == "--version" ||
                       !app.get_subcommands([&](CLI::App* s) { return s->get_name() == first; }).empty();
    if (!known) {
      std::string names;
      for (const CLI::App* s : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + s->get_name();
      std::fprintf(stderr, "tdgr: error: unknown %s '%s'; subcommands: %s (see tdgr --help)\n",
                   first[0] == '-' ? "flag" : "subcommand", first.c_str(), names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tdgr: error: %s (see tdgr --help)\n", e.what());
    return 2;
  }
  // Required values are checked here, after CLI11 has reported unknown flags (it checks them last).
  if (*c && collect.out.empty()) return usage_error("collect: --out FILE is required");
  if (*info && info_path.empty()) return usage_error("data-info: a dataset FILE is required");
  if (*rep && report_runs.empty()) return usage_error("report: at least one RUN directory is required");
  if (*tr && train.run.out_dir.empty()) return usage_error("train: --out DIR is required");
  if (*tr && train.run.resume && train.run.continue_run)
    return usage_error("train: --resume and --continue exclude each other");
  if (*ty && toy.out.empty()) return usage_error("toy: --out DIR is required");
  if (*ab && ablate.base.run.out_dir.empty()) return usage_error("ablate: --out DIR is required");
  if (*sw && sweep.base.run.out_dir.empty()) return usage_error("sweep: --out DIR is required");
  if (*sw && sweep.submit && !sweep.slurm) return usage_error("sweep: --submit goes with --slurm");
  if (*sw && sweep.print_commands + sweep.slurm + sweep.status > 1)
    return usage_error("sweep: --print-commands, --slurm and --status exclude each other");
  sweep.preset_given = sweep_preset->count() > 0;
  for (CLI::Option* o : sweep_flags)
    if (o->count()) sweep.base.overrides.push_back(o->get_name());
  if (*ex && exp.run_dir.empty()) return usage_error("export: --run DIR is required");
  if (*fid && fidelity_run.empty()) return usage_error("fidelity: --run DIR is required");
  for (CLI::Option* o : ablate_flags)
    if (o->count()) ablate.base.overrides.push_back(o->get_name());
  for (CLI::Option* o : train_flags)
    if (o->count()) train.overrides.push_back(o->get_name());
  try {
    if (*c) return tdgr::run_collect(collect);
    if (*info) return tdgr::run_data_info(info_path, info_compare, info_trace);
    if (*tr) return tdgr::run_train(train);
    if (*ty) return tdgr::run_toy(toy);
    if (*ab) return tdgr::run_ablate(ablate);
    if (*sw) return tdgr::run_sweep(sweep);
    if (*rep)
      return tdgr::run_report(report_runs, report_reference, report_format, report_memory_svg,
                              report_figures);
    if (*ex) return tdgr::run_export(exp);
    if (*fid) return tdgr::run_fidelity(fidelity_run, fidelity_stage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tdgr: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
