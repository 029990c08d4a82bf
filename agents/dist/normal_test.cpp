// Diagonal Normal: sample moments, log-density, KLs against Monte Carlo, gradient checks.
#include "agents/dist/normal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;
constexpr int kSamples = 100000;
constexpr double kGradTol = 1e-6;  // central differences in double: error ~1e-9

TEST(Normal, SampleMomentsMatch) {
  Rng rng(1);
  TapeD t;
  M mean(1, 2), var(1, 2), eps;
  mean << 0.3, -1.0;
  var << 0.5, 2.0;
  fill_normal(eps, kSamples, 2, rng);
  const M& z = t.value(normal_rsample(t, t.input(mean), t.input(var), eps));  // (N, 2)
  for (Eigen::Index c = 0; c < 2; ++c)
    expect_moments(column(z, c), {mean(0, c), var(0, c), 3 * var(0, c) * var(0, c)}, "normal");
}

TEST(Normal, LogProbMatchesClosedForm) {
  TapeD t;
  M x(2, 3), mean(2, 3), var(2, 3);
  x << 0.1, -2, 3, 0, 1, -1;
  mean << 0, 1, 2, -1, 0.5, 0;
  var << 1, 0.2, 4, 0.7, 1.5, 0.01;
  const M& lp = t.value(normal_log_prob(t, t.input(x), t.input(mean), t.input(var)));
  for (Eigen::Index r = 0; r < 2; ++r) {
    double want = 0;
    for (Eigen::Index c = 0; c < 3; ++c)
      want += -0.5 * std::log(2 * std::numbers::pi * var(r, c)) -
              0.5 * (x(r, c) - mean(r, c)) * (x(r, c) - mean(r, c)) / var(r, c);
    EXPECT_NEAR(lp(r, 0), want, 1e-12);
  }
}

// KL(q || p) = E_q[log q(z) - log p(z)]: the analytic KL must lie within 4 Monte Carlo
// standard errors (the sample standard deviation of log q - log p over sqrt(N)).
TEST(Normal, KlMatchesMonteCarlo) {
  Rng rng(2);
  TapeD t;
  M mq(1, 3), vq(1, 3), mp(1, 3), vp(1, 3), eps;
  mq << 0.5, -1, 2;
  vq << 0.3, 1.2, 2;
  mp << 0, 0.4, 1;
  vp << 1, 0.5, 3;
  fill_normal(eps, kSamples, 3, rng);
  const Var q_mean = t.input(mq), q_var = t.input(vq), p_mean = t.input(mp), p_var = t.input(vp);
  const Var z = normal_rsample(t, q_mean, q_var, eps);
  const M log_q = t.value(normal_log_prob(t, z, q_mean, q_var));
  const M log_p = t.value(normal_log_prob(t, z, p_mean, p_var));
  const M log_p0 = t.value(normal_log_prob(t, z, t.fill(1, 3, 0.0), t.fill(1, 3, 2.5)));
  std::vector<double> diff(kSamples), diff0(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    diff[i] = log_q(i, 0) - log_p(i, 0);
    diff0[i] = log_q(i, 0) - log_p0(i, 0);
  }
  const Estimate mc = estimate(diff), mc0 = estimate(diff0);
  EXPECT_NEAR(t.scalar(normal_kl(t, q_mean, q_var, p_mean, p_var)), mc.mean, 4 * mc.se);
  EXPECT_NEAR(t.scalar(normal_kl_to_centered(t, q_mean, q_var, 2.5)), mc0.mean, 4 * mc0.se);
  // With prior variance 1 it is PEARL's sum 0.5 (-log var + var + mean^2 - 1).
  double pearl = 0;
  for (int c = 0; c < 3; ++c)
    pearl += 0.5 * (-std::log(vq(0, c)) + vq(0, c) + mq(0, c) * mq(0, c) - 1);
  EXPECT_NEAR(t.scalar(normal_kl_to_centered(t, q_mean, q_var)), pearl, 1e-12);
}

TEST(Normal, GradientsMatchFiniteDifferences) {
  Rng rng(3);
  nn::Param<double> mean = make_param("mean", 4, 3, -1, 1, 1);
  nn::Param<double> var = make_param("var", 4, 3, 0.2, 2, 2);
  nn::Param<double> mean_p = make_param("mean_p", 4, 3, -1, 1, 3);
  nn::Param<double> var_p = make_param("var_p", 4, 3, 0.2, 2, 4);
  M eps;
  fill_normal(eps, 4, 3, rng);
  auto q = [&](TapeD& t) { return std::pair{t.param(mean), t.param(var)}; };
  EXPECT_LT(nn::gradient_error({&mean, &var},
                               [&](TapeD& t) {
                                 auto [m, v] = q(t);
                                 return weigh(t, normal_rsample(t, m, v, eps));
                               }),
            kGradTol);
  EXPECT_LT(nn::gradient_error({&mean, &var, &mean_p, &var_p},
                               [&](TapeD& t) {
                                 auto [m, v] = q(t);
                                 const Var p = t.param(mean_p), pv = t.param(var_p);
                                 const Var x = normal_rsample(t, m, v, eps);
                                 return t.add(weigh(t, normal_kl(t, m, v, p, pv)),
                                              weigh(t, normal_log_prob(t, x, p, pv), 7));
                               }),
            kGradTol);
  EXPECT_LT(nn::gradient_error({&mean, &var},
                               [&](TapeD& t) {
                                 auto [m, v] = q(t);
                                 return weigh(t, normal_kl_to_centered(t, m, v, 2.5));
                               }),
            kGradTol);
}

}  // namespace
}  // namespace ocean::dist
