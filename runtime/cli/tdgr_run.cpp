// tdgr-run: run a controller on CW10 tasks through the runtime's control loop and report the results.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/control_loop.hpp"
#include "runtime/rng.hpp"
#include "runtime/task_registry.hpp"
#include "runtime/version.hpp"

namespace {

struct Options {
  std::vector<std::string> tasks;
  std::string controller = "expert";
  int episodes = 100;
  int max_steps = 200;
  std::uint64_t seed = 1;
};

int run_tasks(const Options& opt) {
  std::vector<const tdgr::TaskEntry*> entries;
  for (const std::string& name : opt.tasks) {
    if (name == "cw10") {
      for (int i = 0; i < tdgr::task_count(); ++i) entries.push_back(&tdgr::task_entry(i));
      continue;
    }
    const tdgr::TaskEntry* e = tdgr::find_task(name);
    if (!e) {
      std::fprintf(stderr, "tdgr-run: error: --task: unknown task '%s'; valid tasks: %s, or cw10\n",
                   name.c_str(), tdgr::task_names().c_str());
      return 2;
    }
    entries.push_back(e);
  }
  std::printf("%-18s %8s %9s %5s %5s %7s %12s\n", "task", "success", "mean len", "min", "max", "faults",
              "env steps/s");
  double success_sum = 0;
  for (const tdgr::TaskEntry* e : entries) {
    tdgr::Status status;
    auto task = e->create(e->info, &status);
    if (!task) {
      std::fprintf(stderr, "tdgr-run: error: %s\n", status.what());
      return 1;
    }
    tdgr::ExpertController controller(e->expert);
    tdgr::EpisodeOptions eo;
    eo.max_steps = opt.max_steps;
    int successes = 0, faults = 0, min_len = opt.max_steps, max_len = 0;
    long steps = 0, success_steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int ep = 0; ep < opt.episodes; ++ep) {
      const std::uint64_t seed = tdgr::derive_seed(tdgr::derive_seed(opt.seed, "eval"), ep);
      const tdgr::EpisodeResult r = tdgr::run_episode(*task, controller, seed, eo);
      steps += r.steps;
      faults += r.faults != 0;
      if (r.success) {
        ++successes;
        success_steps += r.steps;
        min_len = std::min(min_len, r.steps);
        max_len = std::max(max_len, r.steps);
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = opt.episodes ? double(successes) / opt.episodes : 0.0;
    success_sum += rate;
    std::printf("%-18s %8.3f %9.1f %5d %5d %7d %12.0f\n", e->info.name, rate,
                successes ? double(success_steps) / successes : 0.0, successes ? min_len : 0, max_len, faults,
                secs > 0 ? steps / secs : 0.0);
    std::fflush(stdout);
  }
  if (entries.size() > 1) std::printf("%-18s %8.3f\n", "average", success_sum / entries.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tdgr-run: run a controller on the CW10 tasks in the fixed-memory runtime"};
  app.set_version_flag("--version", tdgr::version_report("tdgr-run"));
  Options opt;
  app.add_option("--task,--tasks", opt.tasks, "task names (push, push-v2, ...) or cw10 for all ten; required")
      ->delimiter(',');
  app.add_option("--controller", opt.controller, "who acts: expert (the scripted policy)")
      ->check(CLI::IsMember({"expert"}));
  app.add_option("--episodes", opt.episodes, "episodes per task")->check(CLI::Range(1, 1000000));
  app.add_option("--max-steps", opt.max_steps, "step limit per episode")->check(CLI::Range(1, 100000));
  app.add_option("--seed", opt.seed, "seed of the episode placements");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tdgr-run: error: %s (see tdgr-run --help)\n", e.what());
    return 2;
  }
  // Checked after parsing so that an unknown flag is reported first.
  if (opt.tasks.empty()) {
    std::fprintf(stderr, "tdgr-run: error: --task NAME is required (see tdgr-run --help)\n");
    return 2;
  }
  return run_tasks(opt);
}
