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

// One stored trajectory step by step: the hand, the grip reading, the first object and the action (the
// contact and tracking calibration reads where two scenes part).
void print_trace(const Dataset& ds, const std::string& spec, const std::string& path) {
  const std::size_t colon = spec.find(':');
  const std::string task = spec.substr(0, colon);
  int wanted = 0;
  if (colon != std::string::npos) {
    const std::string k = spec.substr(colon + 1);
    if (k.empty() || k.find_first_not_of("0123456789") != std::string::npos || k.size() > 6)
      throw std::runtime_error("--trace: expected TASK or TASK:K with K a trajectory number, found '" + spec +
                               "'");
    wanted = std::stoi(k);
  }
  int seen = 0;
  for (const Trajectory& t : ds.trajectories) {
    if (t.task != task || seen++ != wanted) continue;
    std::printf("\n  %s trajectory %d (seed %llu, %d steps)\n", task.c_str(), wanted,
                static_cast<unsigned long long>(t.seed), t.length);
    std::printf(
        "  step    hand x  hand y  hand z   grip |   obj x   obj y   obj z |  act x  act y  act z   grip\n");
    for (int i = 0; i < t.length; ++i) {
      const float* o = t.observations.data() + static_cast<std::size_t>(i) * kObsDim;
      const float* a = t.actions.data() + static_cast<std::size_t>(i) * kActionDim;
      std::printf("  %4d  %7.4f %7.4f %7.4f  %5.3f | %7.4f %7.4f %7.4f | %6.2f %6.2f %6.2f %6.2f\n", i, o[0],
                  o[1], o[2], o[3], o[4], o[5], o[6], a[0], a[1], a[2], a[3]);
    }
    return;
  }
  throw std::runtime_error(path + ": --trace " + spec + ": the dataset holds " + std::to_string(seen) +
                           " trajectories of '" + task + "'");
}

int run_data_info(const std::string& path, bool compare, const std::string& trace) {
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
  if (!trace.empty()) print_trace(ds, trace, path);
  return 0;
}

}  // namespace tdgr
