// tdgr sweep: expands the sweep (its file, then the command line's settings and axes) and runs, prints,
// writes for Slurm or lists its points (trainer/sweep_runner.hpp).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "trainer/cli/commands.hpp"
#include "trainer/config_fields.hpp"
#include "trainer/sweep.hpp"
#include "trainer/sweep_runner.hpp"

namespace fs = std::filesystem;

namespace tdgr {

int add_flag_settings(const TrainArgs& args, SweepSpec& spec) {
  int threads = 0;
  for (const std::string& flag : args.overrides) {
    const ConfigField* f = config_field_by_flag(flag);
    if (!f) throw std::logic_error("unhandled flag " + flag);
    if (flag == "--threads") {
      threads = args.given.threads;
      continue;
    }
    const SweepSetting s = make_setting(flag, field_value(*f, args.given), "the command line");
    bool replaced = false;
    for (SweepSetting& old : spec.settings)
      if (old.flag == s.flag) old = s, replaced = true;
    if (!replaced) spec.settings.push_back(s);
  }
  return threads;
}

int run_sweep(const SweepArgs& args) {
  SweepSpec spec;
  if (!args.file.empty()) spec = load_sweep_file(args.file);
  if (args.preset_given || args.file.empty()) spec.preset = args.base.preset;
  const int threads = add_flag_settings(args.base, spec);  // 0: not given
  for (const std::string& a : args.axes) spec.axes.push_back(parse_axis(a));
  const std::vector<SweepPoint> points = expand_sweep(spec);
  const SweepLayout layout = SweepLayout::at(args.base.run.out_dir);
  const std::string binary = own_binary();

  if (args.status) {
    print_sweep_status(points, layout);
    return 0;
  }
  if (args.print_commands) {
    for (const std::string& line : sweep_commands(spec, points, layout, binary, threads))
      std::printf("%s\n", line.c_str());
    return 0;
  }
  if (args.slurm) {
    SlurmOptions so;
    so.time_limit = args.time_limit;
    so.partition = args.partition;
    const int listed = write_slurm_script(spec, points, layout, binary, threads, so);
    if (listed == 0) {
      std::printf("tdgr sweep: all %zu runs are complete; nothing to submit\n", points.size());
      return 0;
    }
    std::printf("tdgr sweep: %s: a job array of %d run%s (of %zu)\n", layout.slurm_script().c_str(), listed,
                listed == 1 ? "" : "s", points.size());
    if (!args.submit) return 0;
    std::fflush(stdout);
    const std::string cmd = "sbatch " + shell_quote(layout.slurm_script());
    const int rc = std::system(cmd.c_str());
    if (rc != 0) throw std::runtime_error("sweep: `" + cmd + "` failed (status " + std::to_string(rc) + ")");
    return 0;
  }
  const int jobs = std::min<int>(args.jobs, static_cast<int>(std::max<size_t>(1, points.size())));
  return run_sweep_locally(spec, points, layout, binary, jobs, threads_per_run(threads, jobs)) == 0 ? 0 : 1;
}

}  // namespace tdgr
