#pragma once
// The trainer's one way of using threads for a batch of work: run, join, and report the failure a
// sequential loop would have reported. Threads are created per call (calls here are seconds long, so
// their start-up does not show) and the caller's thread is worker 0.
//
// Results stay bit-identical for every thread count as long as each item's result depends only on the
// item (and on state owned by its worker that the item fully resets), never on which worker ran it.
#include <cstddef>
#include <functional>

namespace tdgr {

// body(w) on workers w = 0 .. workers - 1 at once; every worker runs to its end, then the exception of
// the lowest-numbered worker that threw, if any, is rethrown.
void run_workers(int workers, const std::function<void(int worker)>& body);

// body(i, w) once for each item i in [0, n), handed out in increasing order to min(threads, n) workers.
// After an item throws no further items are handed out; the exception of the lowest item that threw is
// rethrown: the one a plain loop over the items would have stopped at.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t item, int worker)>& body);

}  // namespace tdgr
