// Gamma: the CDF against closed forms, dF/dalpha against finite differences of the CDF, the
// implicit reparameterisation gradient against finite differences of the inverse CDF (common
// random numbers), sample moments, and a gradient check of sample -> loss.
#include "agents/dist/gamma.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;

const std::vector<double> kShapes = {0.05, 0.2, 1.0, 5.0, 20.0, 50.0};
const std::vector<double> kLevels = {0.001, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999};
constexpr double kRelTol = 1e-6;  // the accuracy asked of dF/dalpha and dz/dalpha

// Richardson-extrapolated central difference of f at x with step h: error O(h^4).
template <class F>
double derivative(F f, double x, double h) {
  const double d1 = (f(x + h) - f(x - h)) / (2 * h);
  const double d2 = (f(x + h / 2) - f(x - h / 2)) / h;
  return (4 * d2 - d1) / 3;
}

TEST(Gamma, CdfMatchesClosedForms) {
  for (double z : {0.01, 0.3, 1.0, 2.5, 4.0, 10.0, 30.0}) {
    EXPECT_NEAR(gamma_cdf(1.0, z), -std::expm1(-z), 1e-14) << z;
    EXPECT_NEAR(gamma_cdf(0.5, z), std::erf(std::sqrt(z)), 1e-14) << z;
    EXPECT_NEAR(gamma_cdf(3.0, z), 1 - std::exp(-z) * (1 + z + z * z / 2), 1e-14) << z;
  }
}

TEST(Gamma, QuantileInvertsCdf) {
  for (double a : kShapes)
    for (double u : kLevels)
      EXPECT_NEAR(gamma_cdf(a, std::exp(gamma_log_quantile(a, u))), u, 1e-14 + 1e-12 * u)
          << a << " " << u;
}

TEST(Gamma, CdfDerivativeMatchesFiniteDifferences) {
  double worst = 0;
  for (double a : kShapes) {
    for (double u : kLevels) {
      const double z = std::exp(gamma_log_quantile(a, u));
      const double analytic = gamma_cdf_dalpha(a, z);
      const double numeric =
          derivative([&](double x) { return gamma_cdf(x, z); }, a, 1e-4 * std::min(a, 1.0));
      const double rel = std::abs(analytic - numeric) / std::abs(numeric);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, kRelTol) << "alpha " << a << " u " << u;
    }
  }
  std::printf("dF/dalpha: worst relative error vs finite differences %.3g\n", worst);
}

// dz/dalpha at fixed u: z(alpha) = F^-1(u; alpha) by bisection in double, differenced.
TEST(Gamma, ImplicitGradientMatchesInverseCdfDifferences) {
  double worst = 0;
  for (double a : kShapes) {
    for (double u : kLevels) {
      const double log_z = gamma_log_quantile(a, u);
      const double analytic = std::exp(log_z) * gamma_dlogz_dalpha(a, log_z);
      const double numeric = derivative(
          [&](double x) { return std::exp(gamma_log_quantile(x, u)); }, a, 1e-4 * std::min(a, 1.0));
      const double rel = std::abs(analytic - numeric) / std::abs(numeric);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, kRelTol) << "alpha " << a << " u " << u;
    }
  }
  std::printf("dz/dalpha: worst relative error vs inverse-CDF differences %.3g\n", worst);
}

// Far below the smallest double, F ~ z^alpha / Gamma(alpha + 1), so
// d log z / d alpha -> (digamma(alpha + 1) - log z) / alpha.
TEST(Gamma, ImplicitGradientSurvivesUnderflow) {
  for (double a : {0.01, 0.05}) {
    const double log_z = -2000.0;
    EXPECT_NEAR(gamma_dlogz_dalpha(a, log_z), (nn::digamma(a + 1) - log_z) / a, 1e-9 / a) << a;
  }
}

TEST(Gamma, SampleMomentsMatch) {
  Rng rng(5);
  for (double a : {0.2, 1.0, 5.0}) {
    std::vector<double> x(100000);
    for (double& v : x) v = std::exp(gamma_log_sample(a, rng));
    expect_moments(x, {a, a, 3 * a * a + 6 * a}, "gamma shape " + std::to_string(a));
  }
}

// The sample is a deterministic function of alpha when its uniform u is fixed and z is the
// inverse CDF; the tape's implicit gradient must then match finite differences of the loss.
TEST(Gamma, SampleGradientMatchesFiniteDifferences) {
  nn::Param<double> alpha;
  alpha.name = "alpha";
  alpha.value.resize(2, 3);
  alpha.value << 0.2, 1.0, 5.0, 0.05, 2.5, 50.0;
  M u(2, 3);
  u << 0.3, 0.9, 0.05, 0.6, 0.5, 0.99;
  const double err = nn::gradient_error({&alpha}, [&](TapeD& t) {
    M log_z(2, 3);
    for (Eigen::Index i = 0; i < 6; ++i)
      log_z.data()[i] = gamma_log_quantile(alpha.value.data()[i], u.data()[i]);
    return weigh(t, gamma_rsample(t, t.param(alpha), log_z));
  });
  EXPECT_LT(err, 1e-6);
}

TEST(Gamma, TapeSamplesFromRng) {
  Rng rng(6);
  TapeD t;
  const M a = M::Constant(1, 20000, 2.0);
  const M& z = t.value(gamma_rsample(t, t.input(a), rng));
  EXPECT_NEAR(z.mean(), 2.0, 4 * std::sqrt(2.0 / 20000));
}

}  // namespace
}  // namespace ocean::dist
