#pragma once
// Helpers shared by the distribution tests: sample moments against analytic ones within 4
// standard errors, Monte Carlo estimates with their standard errors, Gaussian quadrature of
// moments that have no closed form, and a fixed random weighting that turns any node into a
// scalar loss for finite-difference checks.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "agents/nn/layers.h"
#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean::dist::testing {

/// Analytic mean, variance and fourth central moment of a scalar variable.
struct Moments {
  double mean, var, mu4;
};

/// Moments from the raw moments E[x], E[x^2], E[x^3], E[x^4].
inline Moments from_raw(double m1, double m2, double m3, double m4) {
  return {m1, m2 - m1 * m1, m4 - 4 * m1 * m3 + 6 * m1 * m1 * m2 - 3 * m1 * m1 * m1 * m1};
}

/// Checks the sample mean and the unbiased sample variance of x against m, each within 4 of
/// its analytic standard errors: sqrt(var / N) for the mean and
/// sqrt((mu4 - var^2 (N - 3) / (N - 1)) / N) for the variance.
inline void expect_moments(const std::vector<double>& x, const Moments& m,
                           const std::string& what) {
  const double n = static_cast<double>(x.size());
  double mean = 0;
  for (double v : x) mean += v;
  mean /= n;
  double var = 0;
  for (double v : x) var += (v - mean) * (v - mean);
  var /= n - 1;
  const double se_mean = std::sqrt(m.var / n);
  const double se_var = std::sqrt((m.mu4 - m.var * m.var * (n - 3) / (n - 1)) / n);
  EXPECT_LT(std::abs(mean - m.mean), 4 * se_mean) << what << ": mean " << mean << " vs " << m.mean;
  EXPECT_LT(std::abs(var - m.var), 4 * se_var) << what << ": variance " << var << " vs " << m.var;
}

/// A Monte Carlo estimate and its standard error.
struct Estimate {
  double mean, se;
};
inline Estimate estimate(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0, sq = 0;
  for (double v : x) mean += v;
  mean /= n;
  for (double v : x) sq += (v - mean) * (v - mean);
  return {mean, std::sqrt(sq / (n - 1) / n)};
}

/// Moments of f(X), X ~ N(mu, sigma^2), by the trapezoidal rule on mu + sigma * [-12, 12]
/// (exponentially accurate for smooth f).
template <class F>
Moments normal_moments(F f, double mu, double sigma) {
  constexpr int kPoints = 24001;
  const double h = 24.0 / (kPoints - 1);
  double m[4] = {0, 0, 0, 0};
  for (int i = 0; i < kPoints; ++i) {
    const double e = -12.0 + i * h;
    const double w = h * std::exp(-0.5 * e * e) / std::sqrt(2 * std::numbers::pi);
    const double y = f(mu + sigma * e);
    double p = 1;
    for (double& mk : m) mk += w * (p *= y);
  }
  return from_raw(m[0], m[1], m[2], m[3]);
}

/// Column c of a matrix as a vector.
inline std::vector<double> column(const nn::Matrix<double>& x, Eigen::Index c) {
  std::vector<double> v(static_cast<size_t>(x.rows()));
  for (Eigen::Index r = 0; r < x.rows(); ++r) v[static_cast<size_t>(r)] = x(r, c);
  return v;
}

/// A parameter of shape (rows, cols) with entries uniform in [lo, hi).
inline nn::Param<double> make_param(const std::string& name, int rows, int cols, double lo,
                                    double hi, uint64_t seed) {
  Rng rng(seed);
  nn::Param<double> p;
  p.name = name;
  p.value.resize(rows, cols);
  nn::fill_uniform<double>(p.value, lo, hi, rng);
  return p;
}

/// sum(v * w) with fixed random weights w in [-1, 1): a scalar whose gradient reaches every
/// entry of v differently.
inline nn::Var weigh(nn::Tape<double>& t, nn::Var v, uint64_t seed = 99) {
  Rng rng(seed);
  nn::Matrix<double> w(t.value(v).rows(), t.value(v).cols());
  nn::fill_uniform<double>(w, -1.0, 1.0, rng);
  return t.sum(t.mul(v, t.input(w)));
}

}  // namespace ocean::dist::testing
