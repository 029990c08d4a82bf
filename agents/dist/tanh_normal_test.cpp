// Tanh-Normal (SAC's policy): action moments against quadrature, log pi against the direct
// change of variables, the two tanh corrections, the log-std clamp, node count, gradients.
#include "agents/dist/tanh_normal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agents/dist/normal.h"
#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;

TEST(TanhNormal, ActionMomentsMatchQuadrature) {
  Rng rng(1);
  TapeD t;
  M mean(1, 2), log_std(1, 2), eps;
  mean << 0.3, -1.2;
  log_std << -0.5, 0.4;
  fill_normal(eps, 100000, 2, rng);
  const M a = t.value(tanh_normal_rsample(t, t.input(mean), t.input(log_std), eps).action);
  for (Eigen::Index c = 0; c < 2; ++c)
    expect_moments(
        column(a, c),
        normal_moments([](double u) { return std::tanh(u); }, mean(0, c), std::exp(log_std(0, c))),
        "tanh-normal");
}

TEST(TanhNormal, LogProbIsTheChangeOfVariables) {
  Rng rng(2);
  M mean(3, 2), log_std(3, 2), eps;
  mean << 0.1, -0.5, 1.0, 0.0, -2.0, 0.7;
  log_std << -1.0, 0.0, 0.5, -0.3, 0.2, -2.0;
  fill_normal(eps, 3, 2, rng);
  for (TanhCorrection corr : {TanhCorrection::kPearl, TanhCorrection::kExact}) {
    TapeD t;
    const TanhNormalSample s = tanh_normal_rsample(t, t.input(mean), t.input(log_std), eps, corr);
    const M u = t.value(s.u), lp = t.value(s.log_prob);
    for (int r = 0; r < 3; ++r) {
      double want = 0;  // log N(u; mean, std) - log(1 - tanh(u)^2), directly
      for (int c = 0; c < 2; ++c) {
        const double sd = std::exp(log_std(r, c)), x = (u(r, c) - mean(r, c)) / sd;
        want += -0.5 * x * x - std::log(sd) - 0.5 * std::log(2 * std::numbers::pi) -
                std::log(1 - std::tanh(u(r, c)) * std::tanh(u(r, c)));
      }
      // kPearl's 1e-6 inside the log moves each term by at most 1e-6 / (1 - tanh(u)^2).
      EXPECT_NEAR(lp(r, 0), want, corr == TanhCorrection::kExact ? 1e-10 : 1e-4);
    }
  }
}

TEST(TanhNormal, ExactCorrectionStaysFiniteWhereTanhSaturates) {
  TapeD t;
  M mean = M::Constant(1, 1, 30.0), log_std = M::Constant(1, 1, -3.0), eps = M::Zero(1, 1);
  const double lp =
      t.scalar(tanh_normal_rsample(t, t.input(mean), t.input(log_std), eps, TanhCorrection::kExact)
                   .log_prob);
  // log(1 - tanh(u)^2) = 2 log 2 - 2u - 2 softplus(-2u) -> 2 log 2 - 60 at u = 30.
  EXPECT_NEAR(lp, 3.0 - 0.5 * std::log(2 * std::numbers::pi) - (2 * std::numbers::ln2 - 60.0),
              1e-9);
}

TEST(TanhNormal, ClampsLogStdAndRecordsFewNodes) {
  TapeD t;
  nn::Param<double> mean, log_std;
  mean.value = M::Zero(4, 2);
  log_std.value.resize(4, 2);
  log_std.value << 5, -30, 0, 0, 0, 0, 0, 0;
  const M eps = M::Ones(4, 2);
  const Var m = t.param(mean), ls = t.param(log_std);
  const int before = t.size();
  const TanhNormalSample s = tanh_normal_rsample(t, m, ls, eps);
  EXPECT_LE(t.size() - before, 15);
  EXPECT_NEAR(t.value(s.u)(0, 0), std::exp(kLogStdMax), 1e-12);
  EXPECT_NEAR(t.value(s.u)(0, 1), std::exp(kLogStdMin), 1e-20);
  t.backward(t.sum(s.log_prob));
  EXPECT_EQ(log_std.grad(0, 0), 0.0);  // no gradient through the clamp
  EXPECT_EQ(log_std.grad(0, 1), 0.0);
  EXPECT_NE(log_std.grad(1, 0), 0.0);
  EXPECT_NEAR(t.value(tanh_normal_mode(t, t.input(M::Constant(1, 1, 0.4))))(0, 0), std::tanh(0.4),
              1e-15);
}

TEST(TanhNormal, GradientsMatchFiniteDifferences) {
  Rng rng(3);
  nn::Param<double> mean = make_param("mean", 5, 3, -1.5, 1.5, 1);
  nn::Param<double> log_std = make_param("log_std", 5, 3, -1.0, 0.5, 2);
  M eps;
  fill_normal(eps, 5, 3, rng);
  for (TanhCorrection corr : {TanhCorrection::kPearl, TanhCorrection::kExact}) {
    EXPECT_LT(nn::gradient_error({&mean, &log_std},
                                 [&](TapeD& t) {
                                   const TanhNormalSample s = tanh_normal_rsample(
                                       t, t.param(mean), t.param(log_std), eps, corr);
                                   return t.add(weigh(t, s.action), weigh(t, s.log_prob, 5));
                                 }),
              1e-6);
  }
}

}  // namespace
}  // namespace ocean::dist
