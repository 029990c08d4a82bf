#include "tasks/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocean::tasks {
namespace {

TEST(Sampling, SwitchStepsFollowTheDocumentedDistribution) {
  Rng rng(3);
  const int n = 20000;
  double sum[2] = {0, 0};
  int lo[2] = {1000, 1000}, hi[2] = {0, 0};
  for (int i = 0; i < n; ++i) {
    const std::vector<int> s = sample_switch_steps(rng, 3, 500, 30);
    ASSERT_EQ(s.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      sum[k] += s[k];
      lo[k] = std::min(lo[k], s[k]);
      hi[k] = std::max(hi[k], s[k]);
    }
  }
  // [166.7, 333.3] + U(+-30), rounded: within [137, 197] and [303, 363], means at the centres.
  EXPECT_GE(lo[0], 137);
  EXPECT_LE(hi[0], 197);
  EXPECT_GE(lo[1], 303);
  EXPECT_LE(hi[1], 363);
  EXPECT_LE(lo[0], 138);  // the whole range is used
  EXPECT_GE(hi[1], 362);
  EXPECT_NEAR(sum[0] / n, 500.0 / 3, 0.5);  // standard error 17.3 / sqrt(n) = 0.12
  EXPECT_NEAR(sum[1] / n, 1000.0 / 3, 0.5);
}

TEST(Sampling, OneSwitchAtHalfTime) {
  Rng rng(4);
  for (int i = 0; i < 1000; ++i) {
    const std::vector<int> s = sample_switch_steps(rng, 2, 500, 25);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_GE(s[0], 225);
    EXPECT_LE(s[0], 275);
  }
  EXPECT_TRUE(sample_switch_steps(rng, 1, 500, 0).empty());
  EXPECT_THROW(sample_switch_steps(rng, 3, 500, 90), std::invalid_argument);
}

TEST(Sampling, GammaAndBetaHaveTheirMoments) {
  Rng rng(5);
  const int n = 100000;
  for (double shape : {0.2, 1.0, 3.5}) {
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += std::exp(sample_log_gamma(rng, shape));
    EXPECT_NEAR(sum / n, shape, 0.03 * std::max(1.0, shape)) << shape;
  }
  // Beta(0.2, 0.2): mean 1/2, variance ab / ((a+b)^2 (a+b+1)) = 0.04 / (0.16 * 1.4) = 0.1786;
  // P(w < 0.05) = P(w > 0.95) = 0.29 (mass crowds at both ends).
  double sum = 0, sq = 0;
  int ends = 0;
  for (int i = 0; i < n; ++i) {
    const double w = sample_beta(rng, 0.2, 0.2);
    ASSERT_GE(w, 0.0);
    ASSERT_LE(w, 1.0);
    sum += w;
    sq += w * w;
    ends += w < 0.05 || w > 0.95;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.01);
  EXPECT_NEAR(sq / n - mean * mean, 0.1786, 0.005);
  EXPECT_GT(ends, n / 2);
}

TEST(Sampling, SameSeedSameDraws) {
  Rng a(9), b(9);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sample_beta(a, 0.2, 0.2), sample_beta(b, 0.2, 0.2));
}

TEST(Sampling, ShuffleIsAPermutation) {
  Rng rng(1);
  std::vector<int> order = shuffled_indices(rng, 100);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end()));
  std::sort(order.begin(), order.end());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
}

}  // namespace
}  // namespace ocean::tasks
