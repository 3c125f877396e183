// The paper's numbers that tdgr report prints beside a row: the row of the same benchmark, method,
// generator and replay ratio (table (d) below r = 0.9), or none.
#include <doctest/doctest.h>

#include <cmath>

#include "trainer/paper_results.hpp"

using namespace tdgr;

TEST_CASE("paper results: a replay method's row is the one at the run's replay ratio") {
  const PaperResult* at9 = paper_result("cw10", "tdgr", "diffusion", 0.9);
  REQUIRE(at9);
  CHECK(at9->success.mean == 81.9);
  CHECK(at9->forgetting.mean == 14.4);
  const PaperResult* at5 = paper_result("cw10", "dgr", "diffusion", 0.5);
  REQUIRE(at5);
  CHECK(at5->success.mean == 52.8);
  CHECK(at5->success.half == 2.9);
  CHECK(std::isnan(at5->forgetting.mean));  // table (d) has success alone
  CHECK(paper_result("cw10", "tdgr", "diffusion", 0.7)->success.mean == 70.8);
  CHECK(paper_result("cw10", "tdgr", "diffusion", 0.55) == nullptr);  // no such row in the paper
  CHECK(paper_result("cw20", "tdgr", "diffusion", 0.5) == nullptr);   // (d) is CW10 alone
  CHECK(paper_result("cw10", "tdgr", "diffusion", std::nan(""))->success.mean == 81.9);  // unknown: 0.9
  // methods without replay match whatever the run's ratio
  CHECK(paper_result("cw10", "finetune", "", 0.5)->success.mean == 16.4);
  CHECK(paper_result("bb10", "packnet", "", std::nan(""))->success.mean == 26.9);
  CHECK(paper_result("cw10", "tdgr", "gan", 0.9)->success.mean == 17.4);
}
