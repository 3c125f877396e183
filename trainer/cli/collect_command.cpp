#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tdgr/checksum.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/atomic_file.hpp"
#include "trainer/choices.hpp"

#include "trainer/cli/commands.hpp"
#include "trainer/expert_phases.hpp"
#include "trainer/expert_reference.hpp"

namespace tdgr {

int run_collect(CollectArgs args) {
  args.options.clip_actions = !args.raw_actions;
  args.options.reset_obs = parse_choice<ResetObs>(args.reset_obs);
  for (const std::string& name : args.options.tasks)
    if (!find_task(name))
      throw std::runtime_error("--tasks: unknown task '" + name + "'; valid tasks: " + task_names());
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<CollectSummary> summaries;
  std::fprintf(stderr, "collecting %d successful expert trajectories per task on %d threads\n",
               args.options.per_task, args.options.threads);
  const Dataset ds = collect_demonstrations(args.options, &summaries, [](const CollectSummary& s) {
    std::fprintf(stderr, "  %-18s done: %d kept, %d attempts, %.1f s\n", s.task.c_str(), s.kept, s.attempts,
                 s.seconds);
  });
  save_dataset(args.out, ds);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf("%-18s %8s %7s %9s %5s %5s | %10s %9s %6s\n", "task", "success", "retries", "mean len", "min",
              "max", "t-DGR len", "(min-max)", "ratio");
  double success_sum = 0;
  for (const CollectSummary& s : summaries) {
    const double rate = s.attempts ? double(s.kept) / s.attempts : 0.0;
    success_sum += rate;
    const ExpertReference* ref = find_expert_reference(s.task);
    char range[32] = "";
    if (ref) std::snprintf(range, sizeof range, "(%d-%d)", ref->tdgr_min_length, ref->tdgr_max_length);
    std::printf("%-18s %8.3f %7d %9.1f %5d %5d | %10.1f %9s %6.2f\n", s.task.c_str(), rate,
                s.attempts - s.kept, s.mean_length, s.min_length, s.max_length,
                ref ? ref->tdgr_mean_length : 0.0, range, ref ? s.mean_length / ref->tdgr_mean_length : 0.0);
  }
  std::printf("%-18s %8.3f\n", "average", summaries.empty() ? 0.0 : success_sum / summaries.size());
  std::printf("wrote %s: %zu trajectories, actions %s, %.1f s\n", args.out.c_str(), ds.trajectories.size(),
              ds.actions_clipped ? "clipped to [-1, 1]" : "raw", secs);
  return 0;
}

namespace {
// "61.2" or "-" for a figure not measured.
std::string figure(double v, const char* format = "%.1f") {
  if (v < 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, format, v);
  return b;
}
// How far ours is from a reference: "+3.1 %" (relative) or "+0.012" (absolute); "" without both.
std::string drift(double ours, double ref, bool relative) {
  if (ours < 0 || ref <= 0) return "";
  char b[32];
  if (relative)
    std::snprintf(b, sizeof b, "%+.1f %%", 100.0 * (ours / ref - 1.0));
  else
    std::snprintf(b, sizeof b, "%+.3f", ours - ref);
  return b;
}

void print_phase_comparison(const Dataset& ds) {
  std::printf(
      "\n  per task, ours against the reference data (t-DGR's, cw10-tasks.md 4) and Meta-World v2's original "
      "scenes (issue 20);\n  the grasp is the first step that closes the gripper, the phase the steps from "
      "it "
      "to the end,\n  the held grip reading observation 3 from %d steps after the grasp (* : outside the "
      "goal, "
      "5 %% or 0.02)\n",
      kGripSettleSteps);
  std::printf("  %-18s %6s | %7s %7s %8s %8s %8s | %7s %7s %8s | %6s %6s %7s\n", "task", "demos", "length",
              "t-DGR", "vs", "original", "vs", "phase", "orig.", "vs", "grip", "orig.", "vs");
  for (const TaskPhases& p : task_phases(ds)) {
    const ExpertReference* ref = find_expert_reference(p.task);
    const double tdgr_len = ref ? ref->tdgr_mean_length : -1, orig_len = ref ? ref->original_mean_length : -1;
    const double orig_phase = ref ? ref->original_phase_steps : -1,
                 orig_grip = ref ? ref->original_held_grip : -1;
    auto flag = [](double ours, double ref, bool relative) {
      if (ours < 0 || ref <= 0) return "";
      const bool out = relative ? std::abs(ours / ref - 1.0) > 0.05 : std::abs(ours - ref) > 0.02;
      return out ? "*" : "";
    };
    std::printf("  %-18s %6d | %7s %7s %7s%1s %8s %7s%1s | %7s %7s %7s%1s | %6s %6s %6s%1s\n", p.task.c_str(),
                p.demonstrations, figure(p.mean_length).c_str(), figure(tdgr_len).c_str(),
                drift(p.mean_length, tdgr_len, true).c_str(), flag(p.mean_length, tdgr_len, true),
                figure(orig_len).c_str(), drift(p.mean_length, orig_len, true).c_str(),
                flag(p.mean_length, orig_len, true), figure(p.mean_phase_steps).c_str(),
                figure(orig_phase).c_str(), drift(p.mean_phase_steps, orig_phase, true).c_str(),
                flag(p.mean_phase_steps, orig_phase, true), figure(p.mean_held_grip, "%.3f").c_str(),
                figure(orig_grip, "%.3f").c_str(), drift(p.mean_held_grip, orig_grip, false).c_str(),
                flag(p.mean_held_grip, orig_grip, false));
  }
}
}  // namespace

int run_data_info(const std::string& path, bool compare) {
  const std::string bytes = read_file(path);
  const Dataset ds = parse_dataset(bytes, path);  // the checksum first, then the whole file
  char checksum[96];
  describe_checksum(check_checksum_footer(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
                    checksum, sizeof checksum);
  std::printf(
      "%s: verified; %zu trajectories, %zu tasks, max_steps %u, actions %s, seed %llu, reset-obs %s\n",
      path.c_str(), ds.trajectories.size(), ds.tasks.size(), ds.max_steps,
      ds.actions_clipped ? "clipped" : "raw", static_cast<unsigned long long>(ds.seed),
      reset_obs_name(ds.reset_obs));
  std::printf("  checksum %s\n", checksum);
  for (size_t i = 0; i < ds.tasks.size(); ++i) {
    int n = 0;
    long steps = 0;
    for (const Trajectory& t : ds.trajectories)
      if (t.task_index == static_cast<int>(i)) ++n, steps += t.length;
    std::printf("  %-18s %5d trajectories, mean length %.1f\n", ds.tasks[i].c_str(), n,
                n ? double(steps) / n : 0.0);
  }
  if (compare) print_phase_comparison(ds);
  return 0;
}

}  // namespace tdgr
