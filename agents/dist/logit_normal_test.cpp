// Logit-normal: simplex moments against quadrature (K = 2: sigmoid of a Gaussian difference),
// the KL in the Gaussian space against Monte Carlo, and a gradient check of sample -> loss.
#include "agents/dist/logit_normal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agents/dist/normal.h"
#include "agents/dist/testing.h"
#include "agents/nn/gradcheck.h"

namespace ocean::dist {
namespace {

using M = Matrix<double>;
using TapeD = Tape<double>;
using namespace testing;
constexpr int kSamples = 100000;

// softmax(x1, x2)_1 = sigmoid(x1 - x2), x1 - x2 ~ N(mu1 - mu2, v1 + v2).
TEST(LogitNormal, SimplexMomentsMatchQuadrature) {
  Rng rng(1);
  TapeD t;
  M mean(1, 2), var(1, 2), eps;
  mean << 0.8, -0.2;
  var << 0.5, 1.5;
  fill_normal(eps, kSamples, 2, rng);
  const M z = t.value(logit_normal_rsample(t, t.input(mean), t.input(var), eps, 2));
  expect_moments(
      column(z, 0),
      normal_moments([](double x) { return 1 / (1 + std::exp(-x)); }, 1.0, std::sqrt(2.0)),
      "logit-normal");
  EXPECT_NEAR((z.col(0) + z.col(1)).maxCoeff(), 1.0, 1e-15);
}

// The KL to the prior N(0, 2.5) in logit space, against E_q[log q(x) - log p(x)].
TEST(LogitNormal, KlToPriorMatchesMonteCarlo) {
  Rng rng(2);
  TapeD t;
  M mean(1, 3), var(1, 3), eps;
  mean << 1.0, -0.5, 0.2;
  var << 0.4, 2.0, 0.9;
  fill_normal(eps, kSamples, 3, rng);
  const Var m = t.input(mean), v = t.input(var);
  const Var x = normal_rsample(t, m, v, eps);
  const M log_q = t.value(normal_log_prob(t, x, m, v));
  const M log_p =
      t.value(normal_log_prob(t, x, t.fill(1, 3, 0.0), t.fill(1, 3, kLogitNormalPriorVar)));
  std::vector<double> d(kSamples);
  for (int i = 0; i < kSamples; ++i) d[i] = log_q(i, 0) - log_p(i, 0);
  const Estimate mc = estimate(d);
  EXPECT_NEAR(t.scalar(normal_kl_to_centered(t, m, v, kLogitNormalPriorVar)), mc.mean, 4 * mc.se);
}

TEST(LogitNormal, GradientsMatchFiniteDifferences) {
  Rng rng(3);
  nn::Param<double> mean = make_param("mean", 3, 6, -1, 1, 1);
  nn::Param<double> var = make_param("var", 3, 6, 0.2, 2, 2);
  M eps;
  fill_normal(eps, 3, 6, rng);
  EXPECT_LT(nn::gradient_error({&mean, &var},
                               [&](TapeD& t) {
                                 return weigh(t, logit_normal_rsample(t, t.param(mean),
                                                                      t.param(var), eps, 3));
                               }),
            1e-6);
}

}  // namespace
}  // namespace ocean::dist
