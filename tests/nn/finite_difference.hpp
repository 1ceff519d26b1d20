#pragma once
// Central finite differences for gradient tests (double precision). The loss is a fixed
// random linear functional L = sum r_ij y_ij of the output, so dL/dy = r.

#include <grl/core/rng.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace grl_test {

inline std::vector<double> random_vector(std::size_t n, std::uint64_t seed, double lo = -1,
                                         double hi = 1) {
  grl::Rng rng(seed);
  std::vector<double> v(n);
  for (auto& x : v) x = rng.uniform(lo, hi);
  return v;
}

inline double dot(const double* a, const double* b, std::size_t n) {
  double s = 0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/// Numerical gradient of loss() with respect to every value of `x`, perturbed in place.
inline std::vector<double> numeric_gradient(std::span<double> x, const std::function<double()>& loss,
                                            double h = 1e-6) {
  std::vector<double> g(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double keep = x[i];
    x[i] = keep + h;
    const double up = loss();
    x[i] = keep - h;
    const double down = loss();
    x[i] = keep;
    g[i] = (up - down) / (2 * h);
  }
  return g;
}

/// Largest relative error |a - n| / max(|a|, |n|, floor) over all entries; floor keeps
/// near-zero entries from turning rounding noise into a large ratio.
inline double max_relative_error(std::span<const double> analytic, std::span<const double> numeric,
                                 double floor = 1e-2) {
  REQUIRE(analytic.size() == numeric.size());
  double worst = 0;
  for (std::size_t i = 0; i < analytic.size(); ++i) {
    const double scale = std::max({std::abs(analytic[i]), std::abs(numeric[i]), floor});
    worst = std::max(worst, std::abs(analytic[i] - numeric[i]) / scale);
  }
  return worst;
}

/// ||a - n|| / max(||a||, ||n||): the scale-free check over the whole gradient.
inline double relative_norm_error(std::span<const double> a, std::span<const double> n) {
  double d = 0, na = 0, nn = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d += (a[i] - n[i]) * (a[i] - n[i]);
    na += a[i] * a[i];
    nn += n[i] * n[i];
  }
  const double s = std::sqrt(std::max(na, nn));
  return s == 0 ? 0 : std::sqrt(d) / s;
}

inline bool any_nonzero(std::span<const double> v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return x != 0; });
}

/// Checks analytic against numeric: both error measures below 1e-6, and the gradient is not
/// trivially zero (a test that compares zeros with zeros asserts nothing).
inline void check_gradient(std::span<const double> analytic, std::span<const double> numeric) {
  CHECK(any_nonzero(analytic));
  CHECK(max_relative_error(analytic, numeric) < 1e-6);
  CHECK(relative_norm_error(analytic, numeric) < 1e-6);
}

}  // namespace grl_test
