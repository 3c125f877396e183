// tdgr fidelity --run DIR [--stage K]: the replay-fidelity measures (replay/replay_fidelity.hpp) of a
// run's generator as its checkpoints hold it, after every stage (or stage K), per task: for runs
// made before the measures were part of metrics.json, or to look at one stage closely.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "tdgr/task_registry.hpp"
#include "trainer/checkpoint.hpp"
#include "trainer/cli/commands.hpp"
#include "trainer/dataset.hpp"
#include "trainer/methods/method.hpp"
#include "trainer/run_folder.hpp"

namespace fs = std::filesystem;

namespace tdgr {

int run_fidelity(const std::string& run_dir, int stage) {
  const std::vector<std::string> files = RunFolder(run_dir).checkpoint_files();
  if (files.empty()) throw std::runtime_error(run_dir + ": no checkpoints to measure");
  Dataset data, held_out;
  std::printf("| stage | task | spread | coverage (floor) | precision (floor) | channel distance |\n");
  std::printf("|---|---|---|---|---|---|\n");
  bool any = false;
  for (const std::string& f : files) {
    const CheckpointData ck = load_checkpoint(f);
    if (stage > 0 && static_cast<int>(ck.stages_done) != stage) continue;
    const RunConfig cfg = config_from_json(json::parse(ck.config_json, f + ": config_json"));
    std::unique_ptr<Method> method = make_method(cfg);
    if (!method->measures_fidelity())
      throw std::runtime_error(run_dir + ": method '" + cfg.method + "' (replay " +
                               choice_name(cfg.replay.source) + ") has no window generator to measure");
    method->load_state(ck.models, f);
    if (data.trajectories.empty()) {
      data = load_dataset(cfg.data.path);
      held_out =
          collect_held_out(cfg.data.collect_seed, std::min(kFidelityHeldOutPerTask, cfg.data.demos_per_task),
                           cfg.threads, cfg.eval.reset_obs);
    }
    for (const TaskFidelity& t : method->replay_fidelity(data, held_out))
      std::printf("| %u | %s | %.2f | %.4f (%.4f) | %.4f (%.4f) | %.3f |\n", ck.stages_done,
                  task_entry(t.task).info.name, t.spread_ratio, t.coverage, t.coverage_floor, t.precision,
                  t.precision_floor, t.channel_distance);
    std::fflush(stdout);
    any = true;
  }
  if (!any) throw std::runtime_error(run_dir + ": --stage " + std::to_string(stage) + ": no such checkpoint");
  return 0;
}

}  // namespace tdgr
