#pragma once
// Pictures of a run's metrics, as self-contained SVG text.
#include <string>

#include "trainer/run_metrics.hpp"

namespace tdgr {

// The paper's figure 4 from metrics.json: the generator's average diffusion loss on each task's real
// data (y) after each stage (x), one line per task, starting at the stage that introduced the task.
// Returns "" when the metrics have no generator loss matrix.
std::string generator_loss_svg(const RunMetrics& metrics);

}  // namespace tdgr
