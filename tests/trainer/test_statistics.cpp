// tdgr report's statistics against published values: Student's t quantiles for 1 .. 1000 degrees of
// freedom (the old table's 1.645 beyond 10 was 4-9 % too narrow for 11-30 seeds), the t CDF, and Welch's
// test on a worked example.
#include <doctest/doctest.h>

#include "trainer/statistics.hpp"

using namespace tdgr;

TEST_CASE("statistics: Student-t quantiles match the tables at every number of degrees of freedom") {
  // t_{0.95} (two-sided 90 %) from standard tables
  const struct {
    double dof, q;
  } table[] = {{1, 6.313752},  {2, 2.919986},   {3, 2.353363},   {4, 2.131847},  {5, 2.015048},
               {9, 1.833113},  {10, 1.812461},  {11, 1.795885},  {20, 1.724718}, {29, 1.699127},
               {30, 1.697261}, {100, 1.660234}, {1000, 1.646379}};
  for (const auto& row : table) {
    CAPTURE(row.dof);
    CHECK(student_t_quantile(0.95, row.dof) == doctest::Approx(row.q).epsilon(2e-6));
  }
  CHECK(student_t_quantile(0.975, 4) == doctest::Approx(2.776445).epsilon(2e-6));
  CHECK(student_t_quantile(0.05, 7) == doctest::Approx(-1.894579).epsilon(2e-6));
  CHECK(student_t_cdf(0, 3) == doctest::Approx(0.5));
  CHECK(student_t_cdf(1, 1) == doctest::Approx(0.75));  // Cauchy: 1/2 + atan(1)/pi
  CHECK(regularized_beta(0.3, 2, 3) == doctest::Approx(0.3483).epsilon(1e-4));
}

TEST_CASE("statistics: the mean's 90 % interval and Welch's test") {
  const MeanInterval m = mean_interval({0.937, 0.938, 0.895, 0.897, 0.896});
  CHECK(m.n == 5);
  CHECK(m.mean == doctest::Approx(0.9126));
  // sd 0.02251, / sqrt(5) = 0.010067, x t(4) 2.131847
  CHECK(m.half_width == doctest::Approx(0.021462).epsilon(1e-3));
  CHECK(mean_interval({0.5}).half_width == 0);
  // Welch: a worked example (means 20.0 / 22.0; the test statistic and dof by hand)
  const WelchTest w = welch_t_test({19, 20, 21, 20, 20}, {21, 23, 22, 22, 22});
  REQUIRE(w.valid);
  CHECK(w.t == doctest::Approx(-4.472136).epsilon(1e-5));  // -2 / sqrt(0.1 + 0.1)
  CHECK(w.dof == doctest::Approx(8.0));
  CHECK(w.p == doctest::Approx(0.002077).epsilon(1e-3));
  CHECK_FALSE(welch_t_test({1}, {2, 3}).valid);
}
