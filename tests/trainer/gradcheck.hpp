#pragma once
// Finite-difference gradient checks in double precision. The scalar loss is sum(y .* R) for a fixed
// random R, so the upstream gradient dy is R; every analytic gradient (inputs and parameters) is
// compared with a central difference of that loss.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <string>

#include "tdgr/rng.hpp"
#include "trainer/nn/param.hpp"

namespace tdgr::test {

using MatD = nn::Matrix<double>;

// Uniform entries in [lo, hi), drawn in storage order (double for the checks, float for learner batches).
template <class T = double>
nn::Matrix<T> random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double lo = -1, double hi = 1) {
  nn::Matrix<T> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<T>(rng.uniform(lo, hi));
  return m;
}

// Relative error |a - n| / max(1e-3, |a| + |n|): absolute near zero, relative for large gradients.
inline double grad_error(double analytic, double numeric) {
  return std::fabs(analytic - numeric) / std::max(1e-3, std::fabs(analytic) + std::fabs(numeric));
}

// Checks the analytic gradient `analytic` of `loss` w.r.t. every element of `values` (the
// tensor is perturbed in place). Up to max_checks elements, spread evenly, are tested.
inline void check_gradient(const std::string& what, MatD& values, const MatD& analytic,
                           const std::function<double()>& loss, double tol = 1e-6,
                           Eigen::Index max_checks = 200, double h = 1e-5) {
  REQUIRE(values.rows() == analytic.rows());
  REQUIRE(values.cols() == analytic.cols());
  const Eigen::Index n = values.size();
  const Eigen::Index stride = std::max<Eigen::Index>(1, n / max_checks);
  double worst = 0;
  for (Eigen::Index i = 0; i < n; i += stride) {
    double& v = values.data()[i];
    const double old = v;
    v = old + h;
    const double plus = loss();
    v = old - h;
    const double minus = loss();
    v = old;
    const double numeric = (plus - minus) / (2 * h);
    worst = std::max(worst, grad_error(analytic.data()[i], numeric));
  }
  INFO(what << ": worst relative error " << worst);
  CHECK(worst < tol);
}

}  // namespace tdgr::test
