#include "trainer/paper_results.hpp"

#include <cmath>
#include <limits>

namespace tdgr {

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr PaperValue kNa{kNone, kNone};
constexpr double kAny = kNone;  // a method without replay: its row holds for any run's ratio

constexpr PaperResult kPaper[] = {
    // (a) CW10
    {"cw10", "finetune", "", {16.4, 6.4}, {-3.0, 6.0}, {78.8, 7.6}, kAny},
    {"cw10", "multitask", "", {97.0, 1.0}, kNa, kNa, kAny},
    {"cw10", "oewc", "", {18.6, 5.3}, {-6.3, 5.7}, {74.1, 6.1}, kAny},
    {"cw10", "packnet", "", {81.4, 3.7}, {-14.8, 7.8}, {-0.1, 1.2}, kAny},
    {"cw10", "dgr", "gan", {21.2, 3.7}, {-2.6, 3.3}, {74.4, 4.7}, 0.9},
    {"cw10", "cril", "gan", {24.0, 4.4}, {0.3, 4.5}, {72.0, 5.4}, 0.9},
    {"cw10", "tdgr", "gan", {17.4, 4.4}, {0.1, 3.1}, {79.8, 4.2}, 0.9},
    {"cw10", "dgr", "diffusion", {75.0, 5.8}, {-4.3, 5.1}, {17.8, 4.1}, 0.9},
    {"cw10", "cril", "diffusion", {28.4, 10.6}, {-1.1, 2.8}, {68.6, 10.4}, 0.9},
    {"cw10", "tdgr", "diffusion", {81.9, 3.3}, {-0.3, 4.9}, {14.4, 2.5}, 0.9},
    // (b) BB10: success only
    {"bb10", "finetune", "", {21.7, 2.6}, kNa, kNa, kAny},
    {"bb10", "multitask", "", {97.0, 1.0}, kNa, kNa, kAny},
    {"bb10", "oewc", "", {21.8, 1.7}, kNa, kNa, kAny},
    {"bb10", "packnet", "", {26.9, 5.6}, kNa, kNa, kAny},
    {"bb10", "dgr", "gan", {35.6, 4.3}, kNa, kNa, 0.9},
    {"bb10", "cril", "gan", {37.5, 4.7}, kNa, kNa, 0.9},
    {"bb10", "tdgr", "gan", {28.3, 3.9}, kNa, kNa, 0.9},
    {"bb10", "dgr", "diffusion", {75.3, 4.4}, kNa, kNa, 0.9},
    {"bb10", "cril", "diffusion", {53.5, 5.5}, kNa, kNa, 0.9},
    {"bb10", "tdgr", "diffusion", {81.7, 4.0}, kNa, kNa, 0.9},
    // (c) CW20
    {"cw20", "finetune", "", {14.2, 4.0}, {-0.5, 3.0}, {82.2, 5.6}, kAny},
    {"cw20", "multitask", "", {97.0, 1.0}, kNa, kNa, kAny},
    {"cw20", "oewc", "", {19.4, 5.3}, {-2.8, 4.1}, {75.2, 7.5}, kAny},
    {"cw20", "packnet", "", {74.1, 4.1}, {-20.4, 3.4}, {-0.2, 0.9}, kAny},
    {"cw20", "dgr", "gan", {19.0, 2.1}, {0.8, 2.3}, {78.6, 2.3}, 0.9},
    {"cw20", "cril", "gan", {26.7, 6.5}, {-0.6, 0.7}, {72.1, 6.2}, 0.9},
    {"cw20", "tdgr", "gan", {20.6, 6.1}, {0.7, 3.4}, {76.3, 5.3}, 0.9},
    {"cw20", "dgr", "diffusion", {74.1, 4.1}, {18.9, 2.9}, {23.3, 3.3}, 0.9},
    {"cw20", "cril", "diffusion", {50.8, 4.4}, {4.4, 4.9}, {46.1, 5.4}, 0.9},
    {"cw20", "tdgr", "diffusion", {83.9, 3.0}, {30.6, 4.5}, {14.6, 2.9}, 0.9},
    // (d) CW10 at lower replay ratios: success only
    {"cw10", "tdgr", "diffusion", {63.2, 2.6}, kNa, kNa, 0.5},
    {"cw10", "tdgr", "diffusion", {66.3, 4.4}, kNa, kNa, 0.6},
    {"cw10", "tdgr", "diffusion", {70.8, 4.1}, kNa, kNa, 0.7},
    {"cw10", "tdgr", "diffusion", {75.0, 6.9}, kNa, kNa, 0.8},
    {"cw10", "dgr", "diffusion", {52.8, 2.9}, kNa, kNa, 0.5},
    {"cw10", "dgr", "diffusion", {56.9, 4.5}, kNa, kNa, 0.6},
    {"cw10", "dgr", "diffusion", {62.5, 3.6}, kNa, kNa, 0.7},
    {"cw10", "dgr", "diffusion", {69.2, 4.9}, kNa, kNa, 0.8},
};

}  // namespace

const PaperResult* paper_result(const std::string& benchmark, const std::string& method,
                                const std::string& generator, double replay_ratio) {
  const double ratio = std::isnan(replay_ratio) ? 0.9 : replay_ratio;
  for (const PaperResult& r : kPaper)
    if (benchmark == r.benchmark && method == r.method && generator == r.generator &&
        (std::isnan(r.replay_ratio) || std::fabs(r.replay_ratio - ratio) < 1e-9))
      return &r;
  return nullptr;
}

}  // namespace tdgr
