#pragma once
// The paper's table 1 (shared/reference/t-dgr-paper.tex, tables (a)-(c), every replay method at r = 0.9,
// and (d), CW10 t-DGR and DGR at r = 0.5 .. 0.8, success alone): mean and 90 % half-width over 5 seeds,
// in percent, of each method's average success, forward transfer and forgetting; NaN where the paper
// has none (BB10 reports success alone; multitask has no FT or forgetting). tdgr report prints them
// beside a row of the same benchmark, method, generator and replay ratio.
#include <string>

namespace tdgr {

struct PaperValue {
  double mean, half;
};
struct PaperResult {
  const char* benchmark;  // cw10 | cw20 | bb10
  const char* method;     // --method
  const char* generator;  // "diffusion", "gan", or "" for methods without one
  PaperValue success, forward_transfer, forgetting;
  double replay_ratio;  // the row's r; NaN for methods without replay (any run's matches)
};

// The paper's row, or nullptr. replay_ratio: the run's r (NaN: unknown, taken as the paper's 0.9).
const PaperResult* paper_result(const std::string& benchmark, const std::string& method,
                                const std::string& generator, double replay_ratio);

}  // namespace tdgr
