#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "runtime/task_registry.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/config_fields.hpp"
#include "trainer/metrics.hpp"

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
  const json::Value m = run_training(cfg, args.run);

  std::printf("%s %s (preset %s, seed %llu): %s\n", m.at("benchmark").as_string().c_str(),
              m.at("method").as_string().c_str(), m.at("preset").as_string().c_str(),
              static_cast<unsigned long long>(m.at("seed").as_uint64()),
              m.at("complete").as_bool() ? "complete" : "stopped early");
  std::printf("%-18s %8s %12s %11s %9s\n", "task", "final %", "after own %", "forgetting", "FT");
  const json::Value& per = m.at("per_task");
  for (int i = 0; i < kNumTasks; ++i) {
    const json::Value& t = per.at(task_entry(i).info.name);
    const auto& own = t.at("after_own_stage").as_array();
    std::printf("%-18s %8s %12s %11s %9s\n", task_entry(i).info.name, percent_text(t.at("final")).c_str(),
                own.empty() ? "-" : percent_text(own.back()).c_str(),
                percent_text(t.at("forgetting")).c_str(), percent_text(t.at("forward_transfer")).c_str());
  }
  const json::Value& timing = m.at("timing_s");
  std::printf("average success %s%% | forgetting %s | forward transfer %s (fixed 0.5 reference: %s)\n",
              percent_text(m.at("average_success")).c_str(), percent_text(m.at("forgetting")).c_str(),
              percent_text(m.at("forward_transfer")).c_str(),
              percent_text(m.at("forward_transfer_fixed_reference")).c_str());
  std::printf(
      "wall time %.0f s (replay %.0f s, learner %.0f s, generator %.0f s, eval %.0f s), peak RSS %.0f MiB; "
      "results in %s/metrics.json\n",
      timing.at("total").as_double(), timing.at("replay").as_double(), timing.at("learner").as_double(),
      timing.at("generator").as_double(), timing.at("eval").as_double(),
      m.at("peak_rss_bytes").as_double() / (1 << 20), args.run.out_dir.c_str());
  return 0;
}

}  // namespace tdgr
