#pragma once
// Running a sweep's points (trainer/sweep.hpp). Each point is one `tdgr train --continue` process, its
// output appended to OUT/logs/NAME.log, its folder OUT/runs/NAME:
//  - locally, at most `jobs` at a time, finished points skipped and stopped ones resumed;
//  - as commands, one line each, for any scheduler;
//  - as a Slurm job array (OUT/sweep.sbatch) whose task id picks the point, listing only the points
//    not yet complete, so writing and submitting it again resubmits what is unfinished. Near the time
//    limit a task stops its run and requeues itself; the requeued task resumes from the newest checkpoint.
#include <cstdio>
#include <string>
#include <vector>

#include "trainer/sweep.hpp"

namespace tdgr {

struct SweepLayout {
  std::string out;  // absolute, no trailing '/'
  static SweepLayout at(const std::string& dir);
  std::string run_dir(const SweepPoint& p) const { return out + "/runs/" + p.name; }
  std::string log_path(const SweepPoint& p) const { return out + "/logs/" + p.name + ".log"; }
  std::string slurm_script() const { return out + "/sweep.sbatch"; }
};

// Threads for each of `jobs` runs at a time out of `threads` (0: every core), at least one.
int threads_per_run(int threads, int jobs);

// The running binary (/proc/self/exe), so that every point runs the sweep's own tdgr.
std::string own_binary();

// One shell line per point: BINARY train --continue --out ... (threads > 0: --threads threads).
std::vector<std::string> sweep_commands(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                        const SweepLayout& layout, const std::string& binary, int threads);

// Runs the points not complete, `jobs` at a time with `threads` each; prints a line as each starts and
// ends (stderr), and the status table at the end (to `table`). Returns how many are not complete afterwards.
int run_sweep_locally(const SweepSpec& spec, const std::vector<SweepPoint>& points, const SweepLayout& layout,
                      const std::string& binary, int jobs, int threads, std::FILE* table = stdout);

struct SlurmOptions {
  std::string time_limit = "04:00:00";
  std::string partition;  // "" : the cluster's default
  std::string job_name = "tdgr-sweep";
  int requeue_before_s = 300;  // USR1 this long before the time limit: stop and requeue
};

// Writes OUT/sweep.sbatch for the points not complete; returns how many it lists (0: none, no file).
int write_slurm_script(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                       const SweepLayout& layout, const std::string& binary, int threads,
                       const SlurmOptions& slurm);

// The status table of every point (folder, state, stages, success).
void print_sweep_status(const std::vector<SweepPoint>& points, const SweepLayout& layout,
                        std::FILE* to = stdout);

}  // namespace tdgr
