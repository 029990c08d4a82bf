#include "bench/stats.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace ocean::bench {
namespace {

// Coverage of the true mean by the 95% interval over many normal samples of size n. For n = 30
// the percentile bootstrap of the mean is close to mean +- 1.96 sigma_hat sqrt((n-1)/n) / sqrt(n),
// whose coverage is P(|t_29| < 1.96 sqrt(29/30)) = 0.936 (the known slight under-coverage).
// 4000 trials give a standard error of 0.004, so [0.915, 0.955] passes it and fails a wrong
// interval (a 90% one covers 0.89, a 99% one 0.98, one of the sample's spread 1.0).
TEST(Bootstrap, MeanIntervalCoversTheTrueMeanOfNormalSamples) {
  Rng rng(12345);
  const double mu = 2.5, sigma = 3.0;
  const int trials = 4000, n = 30;
  int covered = 0;
  std::vector<double> x(n);
  for (int t = 0; t < trials; ++t) {
    for (double& v : x) v = mu + sigma * rng.normal();
    const Interval ci = bootstrap_mean(x, 0.95, 1000, rng);
    ASSERT_LT(ci.low, ci.high);
    covered += (ci.low <= mu && mu <= ci.high);
  }
  const double coverage = double(covered) / trials;
  std::printf("coverage %.4f\n", coverage);
  EXPECT_GT(coverage, 0.915);
  EXPECT_LT(coverage, 0.955);
}

// The interval of a difference of means covers the true difference as well (2000 trials:
// standard error 0.005).
TEST(Bootstrap, DifferenceIntervalCoversTheTrueDifference) {
  Rng rng(7);
  const int trials = 2000, n = 30;
  int covered = 0;
  std::vector<double> a(n), b(n);
  for (int t = 0; t < trials; ++t) {
    for (double& v : a) v = 1.0 + rng.normal();
    for (double& v : b) v = -0.5 + 2.0 * rng.normal();
    const Interval ci = bootstrap_mean_difference(a, b, 0.95, 1000, rng);
    covered += (ci.low <= 1.5 && 1.5 <= ci.high);
  }
  const double coverage = double(covered) / trials;
  EXPECT_GT(coverage, 0.915);
  EXPECT_LT(coverage, 0.955);
}

TEST(Bootstrap, OneValueOrEqualValuesGiveADegenerateInterval) {
  Rng rng(1);
  const std::vector<double> one = {4.0}, same = {-2.0, -2.0, -2.0};
  const Interval a = bootstrap_mean(one, 0.95, 100, rng);
  EXPECT_EQ(a.low, 4.0);
  EXPECT_EQ(a.high, 4.0);
  const Interval b = bootstrap_mean(same, 0.95, 100, rng);
  EXPECT_EQ(b.low, -2.0);
  EXPECT_EQ(b.high, -2.0);
  EXPECT_DOUBLE_EQ(mean(same), -2.0);
}

TEST(Bootstrap, SameSeedSameInterval) {
  const std::vector<double> x = {1, 5, 2, 8, 3};
  Rng r1(9), r2(9);
  const Interval a = bootstrap_mean(x, 0.95, 500, r1), b = bootstrap_mean(x, 0.95, 500, r2);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_GE(a.low, 1.0);
  EXPECT_LE(a.high, 8.0);
}

TEST(Bootstrap, EmptyInputOrBadLevelThrows) {
  Rng rng(1);
  const std::vector<double> none, x = {1, 2};
  EXPECT_THROW(bootstrap_mean(none, 0.95, 100, rng), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean(x, 1.5, 100, rng), std::invalid_argument);
}

}  // namespace
}  // namespace ocean::bench
