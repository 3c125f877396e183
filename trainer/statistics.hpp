#pragma once
// The statistics of tdgr report: Student's t distribution (its CDF through the regularised incomplete
// beta function, its quantiles by bisection on the CDF, exact for every number of degrees of freedom),
// the mean with its two-sided confidence interval over seeds, and Welch's unequal-variance t-test.
#include <vector>

namespace tdgr {

// I_x(a, b), the regularised incomplete beta function (Lentz's continued fraction), for x in [0, 1].
double regularized_beta(double x, double a, double b);
// P(T <= t) for Student's t with dof > 0 degrees of freedom.
double student_t_cdf(double t, double dof);
// The t with P(T <= t) = p, 0 < p < 1 (to 1e-12 relative).
double student_t_quantile(double p, double dof);

struct MeanInterval {
  int n = 0;
  double mean = 0;
  double half_width = 0;  // 0 for n < 2
};
// The mean of the finite values and the half-width of its two-sided `level` Student-t interval.
MeanInterval mean_interval(const std::vector<double>& values, double level = 0.90);

struct WelchTest {
  double t = 0, dof = 0, p = 1;  // p: two-sided
  bool valid = false;            // both samples need 2+ values and some spread
};
WelchTest welch_t_test(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace tdgr
