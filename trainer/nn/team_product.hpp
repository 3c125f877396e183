#pragma once
// Matrix products and element-wise passes split over a ThreadTeam with results that do not depend on the
// split. A product is cut along its output's columns into runs of a multiple of kProductColumnRun (48),
// or along its output's rows into runs of a multiple of kProductRowRun (8). Eigen's product kernel then
// gives every element the same arithmetic as in the unsplit product: with row-major storage the output's
// columns are the kernel's rows, handled in register blocks of up to 3 packets (at most 48 numbers), and
// its rows are the kernel's columns, in blocks of 4; a run that starts on a multiple of the block keeps
// every element in the kind of block it had, and the depth (the sum) is never split. Measured over
// thousands of shapes for float and double with SSE2, AVX2 and AVX-512, and held by
// tests/trainer/test_thread_team.cpp on every build (a future Eigen that broke it fails the test rather
// than changing a run). So a product here is bit-identical to the plain `dst = lhs * rhs` for every number
// of active workers, and so are the runs that use it. Each product runs through product_into (gemm.hpp):
// Eigen's kernel with its packing buffers kept per thread, the same arithmetic without the heap.
#include <algorithm>

#include "trainer/nn/gemm.hpp"
#include "trainer/nn/tensor.hpp"
#include "trainer/thread_team.hpp"

namespace tdgr::nn {

constexpr Eigen::Index kProductColumnRun = 48;
constexpr Eigen::Index kProductRowRun = 8;

// The least work worth a hand-off: multiply-adds of a product, elements of an element-wise pass. A section
// costs a few microseconds of hand-off and of cache traffic between cores. Measured on this machine
// (bench/bench_unet.cpp --train-threads 2): the small U-net's products (at most 2 M multiply-adds, 30 us)
// gain nothing from a second thread, the paper U-net's (up to 67 M) train 1.5x faster.
// An optimiser step is memory-bound, and splitting it leaves half the weights in the other core's cache for
// the next forward: worth it from about 4 M parameters (the quarter U-net's Adam: 2.8 ms -> 1.7 ms; the
// small one's, 1 M, got slower).
struct TeamTuning {
  Eigen::Index min_macs = Eigen::Index{1} << 21;
  Eigen::Index min_elements = Eigen::Index{1} << 16;
  Eigen::Index min_optimizer_elements = Eigen::Index{1} << 22;
};
namespace detail {
inline TeamTuning& team_tuning_storage() {
  static TeamTuning t;
  return t;
}
}  // namespace detail
inline const TeamTuning& team_tuning() { return detail::team_tuning_storage(); }
inline Eigen::Index min_split_macs() { return team_tuning().min_macs; }
inline Eigen::Index min_split_elements() { return team_tuning().min_elements; }

// Replaces the tuning for its lifetime (tests split tiny nets with thresholds of 0). Not thread-safe: set
// it while no section runs.
class ScopedTeamTuning {
 public:
  explicit ScopedTeamTuning(TeamTuning t) : saved_(team_tuning()) { detail::team_tuning_storage() = t; }
  ~ScopedTeamTuning() { detail::team_tuning_storage() = saved_; }
  ScopedTeamTuning(const ScopedTeamTuning&) = delete;
  ScopedTeamTuning& operator=(const ScopedTeamTuning&) = delete;

 private:
  TeamTuning saved_;
};

// dst (+)= lhs * rhs with dst's columns (and rhs's) or dst's rows (and lhs's) split over `team`
// (nullptr or one active worker: the plain product). dst has its final shape already; Dst may be a matrix
// or a block of one. Each worker packs its share of one operand and all of the other, so the split is
// along the longer side of dst; small products run whole (min_split_macs).
template <class Dst, class Lhs, class Rhs>
void team_product(ThreadTeam* team, Dst&& dst, const Lhs& lhs, const Rhs& rhs, Accumulate acc) {
  const Eigen::Index m = dst.rows(), n = dst.cols();
  const int active = team ? team->active() : 1;
  const bool by_columns = n >= m && n >= 2 * kProductColumnRun;
  const bool by_rows = !by_columns && m >= 2 * kProductRowRun;
  if (active <= 1 || !(by_columns || by_rows) || lhs.cols() == 0 || m * lhs.cols() * n < min_split_macs()) {
    product_into(dst, lhs, rhs, acc);
    return;
  }
  const Eigen::Index run = by_columns ? kProductColumnRun : kProductRowRun, extent = by_columns ? n : m;
  const Eigen::Index runs = extent / run;
  const Eigen::Index parts = std::min<Eigen::Index>(active, runs);
  const Eigen::Index per = (runs + parts - 1) / parts * run;
  team->run(static_cast<int>(parts), [&](int p) {
    // Whole runs for every part; the last also takes the ragged end (extent need not be a multiple).
    const Eigen::Index b = p * per, w = p + 1 == parts ? extent - b : std::min(per, extent - b);
    if (w <= 0) return;
    if (by_columns)
      product_into(dst.middleCols(b, w), lhs, rhs.middleCols(b, w), acc);
    else
      product_into(dst.middleRows(b, w), lhs.middleRows(b, w), rhs, acc);
  });
}

// f(begin, end) over [0, n) cut into runs of `granule` (the last may be shorter), one contiguous share of
// runs per active worker: for element-wise passes whose every element's arithmetic is its own. The
// granule is the least work worth a hand-off (about min_split_elements() elements).
template <class F>
void team_ranges(ThreadTeam* team, Eigen::Index n, Eigen::Index granule, F&& f) {
  const int active = team ? team->active() : 1;
  const Eigen::Index runs = (n + granule - 1) / granule;
  if (active <= 1 || runs <= 1) {
    if (n > 0) f(Eigen::Index{0}, n);
    return;
  }
  const Eigen::Index parts = std::min<Eigen::Index>(active, runs);
  const Eigen::Index per = (runs + parts - 1) / parts * granule;
  team->run(static_cast<int>(parts), [&](int p) {
    const Eigen::Index b = p * per, e = std::min(n, b + per);
    if (b < e) f(b, e);
  });
}

}  // namespace tdgr::nn
