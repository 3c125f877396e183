#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tdgr/task_registry.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/config_fields.hpp"
#include "trainer/metrics.hpp"
#include "trainer/run.hpp"

namespace tdgr {

RunConfig resolve_run_config(const TrainArgs& a) {
  RunConfig c = preset_config(a.preset);
  for (const std::string& flag : a.overrides) {
    const ConfigField* f = config_field_by_flag(flag);
    if (!f) throw std::logic_error("unhandled flag " + flag);
    copy_field(*f, a.given, c);
  }
  return c;
}

int run_train(const TrainArgs& args) {
  if (args.run.resume && !args.overrides.empty())
    std::fprintf(stderr,
                 "tdgr: note: --resume continues with the run's own config.json; %zu flag(s) ignored\n",
                 args.overrides.size());
  const RunConfig cfg = args.run.resume ? RunConfig{} : resolve_run_config(args);
  if (!args.run.resume) validate(cfg);
  const RunMetrics m = run_training(cfg, args.run);

  std::printf("%s %s (preset %s, seed %llu): %s\n", m.benchmark.c_str(), m.method.c_str(), m.preset.c_str(),
              static_cast<unsigned long long>(m.seed), m.complete ? "complete" : "stopped early");
  std::printf("%-18s %8s %12s %11s %9s\n", "task", "final %", "after own %", "forgetting", "FT");
  const ContinualMetrics& c = m.summary;
  for (int i = 0; i < kNumTasks; ++i) {
    const std::vector<double>& own = c.after_own_stage[i];
    std::printf("%-18s %8s %12s %11s %9s\n", task_entry(i).info.name,
                percent_text(c.final_success[i]).c_str(),
                own.empty() ? "-" : percent_text(own.back()).c_str(),
                percent_text(c.task_forgetting[i]).c_str(), percent_text(c.task_forward_transfer[i]).c_str());
  }
  std::printf("average success %s%% | forgetting %s | forward transfer %s (fixed 0.5 reference: %s)\n",
              percent_text(c.average_success).c_str(), percent_text(c.forgetting).c_str(),
              percent_text(c.forward_transfer).c_str(),
              percent_text(c.forward_transfer_fixed_reference).c_str());
  const RunTiming& t = m.timing;
  std::printf(
      "wall time %.0f s (replay %.0f s, learner %.0f s, generator %.0f s, eval %.0f s), peak RSS %.0f MiB; "
      "results in %s/metrics.json\n",
      t.total, t.replay, t.learner, t.generator, t.eval, static_cast<double>(m.peak_rss_bytes()) / (1 << 20),
      args.run.out_dir.c_str());
  return 0;
}

}  // namespace tdgr
