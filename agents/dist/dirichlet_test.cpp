// Dirichlet: sample moments against the Beta marginals, groups and tiny concentrations, the KL
// against Monte Carlo, and gradient checks of sample -> loss (inverse-CDF noise) and of the KL.
#include "agents/dist/dirichlet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agents/dist/gamma.h"
#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;
constexpr int kSamples = 100000;

// x_k ~ Beta(a, a0 - a): E[x^n] = prod_{r < n} (a + r) / (a0 + r).
Moments beta_marginal(double a, double a0) {
  double raw[4], p = 1;
  for (int n = 0; n < 4; ++n) raw[n] = p *= (a + n) / (a0 + n);
  return from_raw(raw[0], raw[1], raw[2], raw[3]);
}

TEST(Dirichlet, SampleMomentsMatchBetaMarginals) {
  Rng rng(1);
  TapeD t;
  M alpha(kSamples, 6);
  alpha.rowwise() = (Eigen::RowVectorXd(6) << 0.2, 1.0, 5.0, 0.7, 0.7, 2.0).finished();
  const M x = t.value(dirichlet_rsample(t, t.input(alpha), rng, 3));  // two groups of 3
  for (int c = 0; c < 6; ++c) {
    const double a0 = c < 3 ? 6.2 : 3.4;
    expect_moments(column(x, c), beta_marginal(alpha(0, c), a0), "dirichlet");
  }
  EXPECT_NEAR((x.leftCols(3).rowwise().sum().array() - 1).abs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR((x.rightCols(3).rowwise().sum().array() - 1).abs().maxCoeff(), 0.0, 1e-12);
}

// With concentrations of 0.01 the Gammas are often far below the smallest double; the rescaling
// in log space must still give finite points of the simplex and finite gradients.
TEST(Dirichlet, TinyConcentrationsStayOnTheSimplex) {
  Rng rng(2);
  nn::Param<float> alpha;
  alpha.value = nn::Matrix<float>::Constant(1000, 3, 0.01f);
  nn::Tape<float> t;
  const Var x = dirichlet_rsample(t, t.param(alpha), rng, 3);
  EXPECT_TRUE(t.value(x).allFinite());
  EXPECT_NEAR((t.value(x).rowwise().sum().array() - 1).abs().maxCoeff(), 0.0, 1e-5);
  t.backward(t.sum(t.square(x)));
  EXPECT_TRUE(alpha.grad.allFinite());
}

double log_density(const M& x, Eigen::Index r, const M& a) {
  double lp = std::lgamma(a.sum());
  for (Eigen::Index k = 0; k < a.cols(); ++k)
    lp += -std::lgamma(a(0, k)) + (a(0, k) - 1) * std::log(x(r, k));
  return lp;
}

// KL(Dir(a) || Dir(b)) = E[log Dir(x; a) - log Dir(x; b)]: within 4 Monte Carlo standard errors.
TEST(Dirichlet, KlMatchesMonteCarlo) {
  Rng rng(3);
  M a(1, 3), b1(1, 3), b2(1, 3);
  a << 1.5, 0.7, 3.0;
  b1 << 0.7, 0.7, 0.7;
  b2 << 2.0, 1.0, 0.5;
  TapeD t;
  const M x = t.value(dirichlet_rsample(t, t.input(M(a.replicate(kSamples, 1))), rng, 3));
  for (const M& b : {b1, b2}) {
    std::vector<double> d(kSamples);
    for (int i = 0; i < kSamples; ++i) d[i] = log_density(x, i, a) - log_density(x, i, b);
    const Estimate mc = estimate(d);
    EXPECT_NEAR(t.scalar(dirichlet_kl(t, t.input(a), t.input(b), 3)), mc.mean, 4 * mc.se);
  }
}

// Fixing each Gamma's uniform u and taking z = F^-1(u; alpha) makes the sample a deterministic
// function of alpha whose derivative is the implicit gradient.
TEST(Dirichlet, SampleGradientMatchesFiniteDifferences) {
  nn::Param<double> alpha;
  alpha.name = "alpha";
  alpha.value.resize(2, 6);
  alpha.value << 0.2, 1.0, 5.0, 0.05, 0.7, 2.0, 3.0, 0.5, 1.5, 20.0, 0.3, 0.9;
  M u(2, 6);
  u << 0.3, 0.9, 0.05, 0.6, 0.5, 0.99, 0.2, 0.7, 0.4, 0.8, 0.01, 0.5;
  const double err = nn::gradient_error({&alpha}, [&](TapeD& t) {
    M log_gammas(2, 6);
    for (Eigen::Index i = 0; i < 12; ++i)
      log_gammas.data()[i] = gamma_log_quantile(alpha.value.data()[i], u.data()[i]);
    return weigh(t, dirichlet_rsample(t, t.param(alpha), log_gammas, 3));
  });
  EXPECT_LT(err, 1e-6);
}

TEST(Dirichlet, KlGradientsMatchFiniteDifferences) {
  nn::Param<double> alpha = make_param("alpha", 3, 6, 0.1, 4.0, 1);
  nn::Param<double> beta = make_param("beta", 3, 6, 0.1, 4.0, 2);
  nn::Param<double> beta_row = make_param("beta_row", 1, 6, 0.3, 2.0, 3);
  EXPECT_LT(nn::gradient_error({&alpha, &beta, &beta_row},
                               [&](TapeD& t) {
                                 const Var a = t.param(alpha);
                                 return t.add(
                                     weigh(t, dirichlet_kl(t, a, t.param(beta), 3)),
                                     weigh(t, dirichlet_kl(t, a, t.param(beta_row), 3), 4));
                               }),
            1e-6);
}

}  // namespace
}  // namespace ocean::dist
