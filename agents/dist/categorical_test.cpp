// Categorical: Gumbel-softmax moments against quadrature (K = 2), the Gumbel-max frequencies,
// both KLs against Monte Carlo, groups, and gradient checks of the relaxed sample and the KLs.
#include "agents/dist/categorical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;
constexpr int kSamples = 100000;

// With K = 2 the concrete sample's first coordinate is sigmoid((l1 - l2 + s) / tau) with
// s = g1 - g2 ~ Logistic(0, 1): its moments by the trapezoidal rule over s.
Moments concrete_moments(double logit_gap, double tau) {
  double m[4] = {0, 0, 0, 0};
  const double h = 1e-3;
  for (double s = -60; s <= 60; s += h) {
    const double w = h * std::exp(-std::abs(s)) / std::pow(1 + std::exp(-std::abs(s)), 2);
    const double x = 1 / (1 + std::exp(-(logit_gap + s) / tau));
    double p = 1;
    for (double& mk : m) mk += w * (p *= x);
  }
  return from_raw(m[0], m[1], m[2], m[3]);
}

TEST(Categorical, GumbelSoftmaxMomentsMatchQuadrature) {
  Rng rng(1);
  for (double tau : {kGumbelTemperature, 1.0}) {
    TapeD t;
    M logits(1, 2), g;
    logits << 0.4, -0.3;
    fill_gumbel(g, kSamples, 2, rng);
    const M x = t.value(gumbel_softmax(t, t.input(logits), g, tau, 2));
    expect_moments(column(x, 0), concrete_moments(0.7, tau), "concrete");
  }
}

// argmax of the relaxed sample is argmax(log p + g): exact categorical draws (Gumbel-max).
std::vector<int> hard_draws(const M& log_p, Rng& rng, double tau) {
  TapeD t;
  M g;
  fill_gumbel(g, kSamples, log_p.cols(), rng);
  const M x = t.value(gumbel_softmax(t, t.input(log_p), g, tau, static_cast<int>(log_p.cols())));
  std::vector<int> k(kSamples);
  for (int i = 0; i < kSamples; ++i) x.row(i).maxCoeff(&k[i]);
  return k;
}

TEST(Categorical, HardFrequenciesMatchProbabilities) {
  Rng rng(2);
  M log_p(1, 3);
  log_p << std::log(0.2), std::log(0.5), std::log(0.3);
  const std::vector<int> k = hard_draws(log_p, rng, kGumbelTemperature);
  for (int c = 0; c < 3; ++c) {
    const double p = std::exp(log_p(0, c));
    std::vector<double> hit(kSamples);
    for (int i = 0; i < kSamples; ++i) hit[i] = k[i] == c;
    expect_moments(hit, {p, p * (1 - p), p * (1 - p) * (1 - 3 * p + 3 * p * p)}, "frequency");
  }
}

// KL(p || q) = E_p[log p(k) - log q(k)]: within 4 Monte Carlo standard errors.
TEST(Categorical, KlsMatchMonteCarlo) {
  Rng rng(3);
  TapeD t;
  M p(1, 4), q(1, 4);
  p << 0.1, 0.2, 0.3, 0.4;
  q << 0.4, 0.3, 0.2, 0.1;
  const M log_p = p.array().log().matrix(), log_q = q.array().log().matrix();
  const std::vector<int> k = hard_draws(log_p, rng, 1.0);
  std::vector<double> d(kSamples), d_uniform(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    d[i] = log_p(0, k[i]) - log_q(0, k[i]);
    d_uniform[i] = log_p(0, k[i]) + std::log(4.0);
  }
  const Estimate mc = estimate(d), mc_uniform = estimate(d_uniform);
  EXPECT_NEAR(t.scalar(categorical_kl(t, t.input(log_p), t.input(log_q))), mc.mean, 4 * mc.se);
  EXPECT_NEAR(t.scalar(categorical_kl_uniform(t, t.input(log_p), 4)), mc_uniform.mean,
              4 * mc_uniform.se);
}

TEST(Categorical, GroupsAreIndependent) {
  TapeD t;
  M logits(1, 6);
  logits << 1, 2, 3, 0, 0, 5;
  const M p = t.value(group_softmax(t, t.input(logits), 3));
  EXPECT_NEAR(p.leftCols(3).sum(), 1.0, 1e-15);
  EXPECT_NEAR(p.rightCols(3).sum(), 1.0, 1e-15);
  const M lp = t.value(group_log_softmax(t, t.input(logits), 3));
  EXPECT_NEAR((lp.array().exp().matrix() - p).norm(), 0.0, 1e-15);
  EXPECT_THROW(group_softmax(t, t.input(logits), 4), std::invalid_argument);
}

TEST(Categorical, GradientsMatchFiniteDifferences) {
  Rng rng(4);
  nn::Param<double> logits = make_param("logits", 3, 6, -2, 2, 1);
  nn::Param<double> other = make_param("other", 3, 6, -2, 2, 2);
  M g;
  fill_gumbel(g, 3, 6, rng);
  EXPECT_LT(nn::gradient_error({&logits},
                               [&](TapeD& t) {
                                 const Var lp = group_log_softmax(t, t.param(logits), 3);
                                 return weigh(t, gumbel_softmax(t, lp, g, 0.33, 3));
                               }),
            1e-6);
  EXPECT_LT(nn::gradient_error({&logits, &other},
                               [&](TapeD& t) {
                                 const Var lp = group_log_softmax(t, t.param(logits), 3);
                                 const Var lq = group_log_softmax(t, t.param(other), 3);
                                 return t.add(weigh(t, categorical_kl(t, lp, lq)),
                                              weigh(t, categorical_kl_uniform(t, lp, 3), 3));
                               }),
            1e-6);
}

}  // namespace
}  // namespace ocean::dist
