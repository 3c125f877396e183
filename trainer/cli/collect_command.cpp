#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "tdgr/checksum.hpp"
#include "tdgr/task_registry.hpp"
#include "trainer/atomic_file.hpp"

#include "trainer/cli/commands.hpp"
#include "trainer/expert_reference.hpp"

namespace tdgr {

int run_collect(CollectArgs args) {
  args.options.clip_actions = !args.raw_actions;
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

int run_data_info(const std::string& path) {
  const std::string bytes = read_file(path);
  const Dataset ds = parse_dataset(bytes, path);  // the checksum first, then the whole file
  char checksum[96];
  describe_checksum(check_checksum_footer(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()),
                    checksum, sizeof checksum);
  std::printf("%s: verified; %zu trajectories, %zu tasks, max_steps %u, actions %s, seed %llu\n",
              path.c_str(), ds.trajectories.size(), ds.tasks.size(), ds.max_steps,
              ds.actions_clipped ? "clipped" : "raw", static_cast<unsigned long long>(ds.seed));
  std::printf("  checksum %s\n", checksum);
  for (size_t i = 0; i < ds.tasks.size(); ++i) {
    int n = 0;
    long steps = 0;
    for (const Trajectory& t : ds.trajectories)
      if (t.task_index == static_cast<int>(i)) ++n, steps += t.length;
    std::printf("  %-18s %5d trajectories, mean length %.1f\n", ds.tasks[i].c_str(), n,
                n ? double(steps) / n : 0.0);
  }
  return 0;
}

}  // namespace tdgr
