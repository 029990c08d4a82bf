#include "bench/stats.h"

#include <gtest/gtest.h>

#include <cmath>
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

// IQM: floor(n / 4) dropped from each end (scipy's trim_mean(x, 0.25)).
TEST(Rliable, InterquartileMeanOfKnownValues) {
  EXPECT_DOUBLE_EQ(iqm(std::vector<double>{8, 1, 7, 2, 6, 3, 5, 4}), 4.5);  // mean(3, 4, 5, 6)
  EXPECT_DOUBLE_EQ(iqm(std::vector<double>{100, 1, 2, 3, -50}), 2.0);       // mean(1, 2, 3)
  EXPECT_DOUBLE_EQ(iqm(std::vector<double>{1, 2, 9}), 4.0);                 // n < 4: the mean
}

// P(X > Y) counts pairs: x = {3, 4} against y = {1, 2, 3}: 3 > 1, 3 > 2, 3 = 3 (a half), and 4
// beats all three: 5.5 of 6 pairs. Across tasks it is the mean of the tasks' values.
TEST(Rliable, ProbabilityOfImprovementOfKnownRuns) {
  EXPECT_DOUBLE_EQ(
      probability_of_improvement(std::vector<double>{3, 4}, std::vector<double>{1, 2, 3}), 5.5 / 6);
  const std::vector<TaskRuns> tasks = {{{3, 4}, {1, 2, 3}}, {{0, 0}, {1, 1}}};
  EXPECT_DOUBLE_EQ(probability_of_improvement(tasks), (5.5 / 6 + 0.0) / 2);
}

// Every run of X above every run of Y: every resample gives 1, so the interval is [1, 1]; two
// samples of one distribution give an interval that holds 0.5; a clear shift of 5 seeds each
// (x ~ N(2, 1), y ~ N(0, 1)) lies above 0.5 and a reversed one below.
TEST(Rliable, StratifiedBootstrapOfTheProbabilityOfImprovement) {
  Rng rng(3);
  const std::vector<TaskRuns> above = {{{5, 6, 7}, {1, 2, 3}}, {{10, 11}, {0, 1, 2}}};
  const Interval one = bootstrap_probability_of_improvement(above, 0.95, 2000, rng);
  EXPECT_EQ(one.low, 1.0);
  EXPECT_EQ(one.high, 1.0);
  std::vector<TaskRuns> same(1), shift(1), reversed(1);
  for (int i = 0; i < 40; ++i) {
    same[0].x.push_back(rng.normal());
    same[0].y.push_back(rng.normal());
  }
  const Interval tie = bootstrap_probability_of_improvement(same, 0.95, 2000, rng);
  EXPECT_LT(tie.low, 0.5);
  EXPECT_GT(tie.high, 0.5);
  for (int i = 0; i < 5; ++i) {
    shift[0].x.push_back(4 + 0.5 * rng.normal());
    shift[0].y.push_back(0.5 * rng.normal());
  }
  reversed[0] = {shift[0].y, shift[0].x};
  EXPECT_GT(bootstrap_probability_of_improvement(shift, 0.95, 2000, rng).low, 0.5);
  EXPECT_LT(bootstrap_probability_of_improvement(reversed, 0.95, 2000, rng).high, 0.5);
}

// The aggregate IQM pools the tasks' normalised runs; its bootstrap redraws within each task,
// so a task whose runs are all equal never changes (two constant tasks: a degenerate interval).
TEST(Rliable, AggregateIqmPoolsTasksAndResamplesWithinEach) {
  const std::vector<std::vector<double>> runs = {{0.1, 0.2, 0.3, 0.4}, {0.5, 0.6, 0.7, 0.8}};
  EXPECT_DOUBLE_EQ(aggregate_iqm(runs), 0.45);  // pooled 8 values: mean(0.3, 0.4, 0.5, 0.6)
  Rng rng(4);
  const std::vector<std::vector<double>> constant = {{1, 1, 1}, {3, 3}};
  const Interval c = bootstrap_aggregate_iqm(constant, 0.95, 500, rng);
  EXPECT_DOUBLE_EQ(c.low, aggregate_iqm(constant));
  EXPECT_DOUBLE_EQ(c.high, aggregate_iqm(constant));
  const Interval r = bootstrap_aggregate_iqm(runs, 0.95, 2000, rng);
  EXPECT_LT(r.low, 0.45);
  EXPECT_GT(r.high, 0.45);
  EXPECT_GE(r.low, 0.1);
  EXPECT_LE(r.high, 0.8);
}

// n = 2 (1.96 + 0.84)^2 s^2 / d^2 (a difference of one pooled standard deviation needs 16 runs
// per method); no difference needs infinitely many.
TEST(Rliable, SeedsNeededForTheObservedEffect) {
  const std::vector<double> y = {-1, 1}, x1 = {0, 2}, xh = {-0.5, 1.5};  // s^2 = 2 in each pair
  // s^2 = 2, d = 1: 2 * 7.849 * 2 = 31.4 -> 32; d = 0.5: 125.6 -> 126.
  EXPECT_EQ(seeds_needed(x1, y), 32);
  EXPECT_EQ(seeds_needed(xh, y), 126);
  EXPECT_TRUE(std::isinf(seeds_needed(y, y)));
  EXPECT_TRUE(std::isnan(seeds_needed(std::vector<double>{1}, y)));
}

}  // namespace
}  // namespace ocean::bench
