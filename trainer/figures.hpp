#pragma once
// Pictures of runs, as self-contained SVG text (trainer/svg.hpp). A run folder gets the first three after
// every stage (run_folder.hpp); tdgr report draws the memory curve of the runs it is given.
#include <string>
#include <vector>

#include "trainer/run_metrics.hpp"

namespace tdgr {

// The paper's figure 4: the generator's average diffusion loss on each task's real data (y) after each
// stage (x), one line per task from the stage that introduced it. "" when the run has no such losses.
std::string generator_loss_svg(const RunMetrics& metrics);

// The success matrix as a heatmap: a row per task, a column per stage done, each cell the task's success
// after that stage (its own stage outlined).
std::string success_heatmap_svg(const RunMetrics& metrics);

// Each task's success (y, %) after each stage (x), one line per task.
std::string task_success_svg(const RunMetrics& metrics);

// The trainer's peak resident memory in each stage (y, MiB) of every run, one line a run labelled by
// labels[i]; "" when no run recorded it.
std::string stage_memory_svg(const std::vector<RunMetrics>& runs, const std::vector<std::string>& labels);

}  // namespace tdgr
