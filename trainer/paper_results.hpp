#pragma once
// The paper's table 1 (shared/reference/t-dgr-paper.tex, tables (a)-(c)): mean and 90 % half-width over
// 5 seeds, in percent, of each method's average success, forward transfer and forgetting; NaN where the
// paper has none (BB10 reports success alone; multitask has no FT or forgetting). tdgr report prints
// them beside a row of the same benchmark, method and generator.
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
};

// The paper's row, or nullptr.
const PaperResult* paper_result(const std::string& benchmark, const std::string& method,
                                const std::string& generator);

}  // namespace tdgr
