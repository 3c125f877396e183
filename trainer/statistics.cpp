#include "trainer/statistics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tdgr {

namespace {

// The continued fraction of I_x(a, b) (modified Lentz), converging for x < (a + 1) / (a + b + 2).
double beta_fraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + num * d;
    c = 1 + num / c;
    if (std::fabs(d) < kTiny) d = kTiny;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + num * d;
    c = 1 + num / c;
    if (std::fabs(d) < kTiny) d = kTiny;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1) < kEps) return h;
  }
  return h;
}

}  // namespace

double regularized_beta(double x, double a, double b) {
  if (!(x >= 0 && x <= 1) || !(a > 0) || !(b > 0))
    throw std::invalid_argument("regularized_beta: bad argument");
  if (x == 0 || x == 1) return x;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(x, a, b) / a;
  return 1 - front * beta_fraction(1 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("student_t_cdf: dof must be positive");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * regularized_beta(x, dof / 2, 0.5);  // P(T > |t|)
  return t > 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: p must be in (0, 1)");
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  double lo = 0, hi = 1;
  while (student_t_cdf(hi, dof) < p) hi *= 2;  // dof 1 at p 0.9999: about 3183
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {
struct Moments {
  int n = 0;
  double mean = 0, var = 0;  // var: unbiased
};
Moments moments(const std::vector<double>& values) {
  Moments m;
  for (double v : values)
    if (std::isfinite(v)) {
      ++m.n;
      m.mean += v;
    }
  if (m.n == 0) return m;
  m.mean /= m.n;
  for (double v : values)
    if (std::isfinite(v)) m.var += (v - m.mean) * (v - m.mean);
  m.var = m.n > 1 ? m.var / (m.n - 1) : 0;
  return m;
}
}  // namespace

MeanInterval mean_interval(const std::vector<double>& values, double level) {
  const Moments m = moments(values);
  MeanInterval r;
  r.n = m.n;
  r.mean = m.n ? m.mean : std::numeric_limits<double>::quiet_NaN();
  if (m.n >= 2) r.half_width = student_t_quantile(0.5 + level / 2, m.n - 1) * std::sqrt(m.var / m.n);
  return r;
}

WelchTest welch_t_test(const std::vector<double>& a, const std::vector<double>& b) {
  const Moments x = moments(a), y = moments(b);
  WelchTest w;
  if (x.n < 2 || y.n < 2) return w;
  const double sx = x.var / x.n, sy = y.var / y.n;
  if (!(sx + sy > 0)) return w;
  w.t = (x.mean - y.mean) / std::sqrt(sx + sy);
  w.dof = (sx + sy) * (sx + sy) / (sx * sx / (x.n - 1) + sy * sy / (y.n - 1));
  w.p = 2 * (1 - student_t_cdf(std::fabs(w.t), w.dof));
  w.valid = true;
  return w;
}

}  // namespace tdgr
