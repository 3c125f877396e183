#pragma once
// Continual-learning metrics from the success matrix s[t][i] (task i after stage t), as the paper
// defines them (§Metrics):
//   average success  SR = mean_i s_i(N)                       (last row)
//   forgetting       F_i = s_i(i) - s_i(N)                    (i's own stage; averaged over passes)
//   forward transfer FT_i = (D_i - D_ref) / (1 - D_ref),  D_i = (s_i(i) + s_i(i-1)) / 2,
//                    D_ref = s_ref_i / 2 from a single-task run; s_i(i-1) = 0 before the first stage.
// and the reference code's variant with the reference fixed at 0.5 ("before" = 0 at the first stage
// of each pass), offered as forward_transfer_fixed_reference. Undefined values (BB10, multitask,
// no reference run) are NaN, written as null.
#include <string>
#include <vector>

#include "trainer/json.hpp"
#include "trainer/stream.hpp"

namespace tdgr {

using SuccessMatrix = std::vector<std::vector<double>>;  // rows: stages; NaN = not evaluated

struct ContinualMetrics {
  double average_success = 0;
  double forgetting = 0;
  double forward_transfer = 0;
  double forward_transfer_fixed_reference = 0;
  std::vector<double> final_success;                 // per task
  std::vector<std::vector<double>> after_own_stage;  // per task, one per occurrence
  std::vector<double> task_forgetting, task_forward_transfer, task_forward_transfer_fixed;
};

// reference: s_ref per task (empty: forward_transfer is NaN). Rows of `matrix` are the stages done.
ContinualMetrics compute_metrics(const std::vector<Stage>& stages, const SuccessMatrix& matrix,
                                 const std::vector<double>& reference, bool single_task_method);

// The summary's keys of metrics.json (average_success ... per_task); NaN is written as null and read back
// as NaN. metrics_from_json reads the members metrics_to_json wrote into v (absent ones stay NaN).
json::Value metrics_to_json(const ContinualMetrics& m);
ContinualMetrics metrics_from_json(const json::Value& v);
// A number that may be null (NaN).
double number_or_nan(const json::Value& v);
std::vector<double> numbers_or_nan(const json::Value& array);
// A share as a percentage with one decimal ("84.8"); "-" for NaN (null in metrics.json) or non-finite.
std::string percent_text(double share);

}  // namespace tdgr
