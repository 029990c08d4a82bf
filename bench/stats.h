#pragma once
// Percentile-bootstrap confidence intervals over seeds (Efron & Tibshirani 1993, ch. 13): the
// interval of a mean, and of the difference of two groups' means, each resampled with
// replacement. With few seeds the percentile interval is too narrow (about 0.90 coverage for 10
// normal samples at a nominal 0.95, 0.75 for 3); `ocean report` prints the number of seeds beside
// it.

#include <span>
#include <vector>

#include "agents/nn/rng.h"

namespace ocean::bench {

/// A confidence interval [low, high] at some level.
struct Interval {
  double low = 0, high = 0;
};

/// Mean of `x` (NaN when empty).
double mean(std::span<const double> x);

/// The `level` (e.g. 0.95) percentile-bootstrap interval of the mean of `x` from `resamples`
/// resamples drawn with `rng`; one value gives the degenerate [x, x].
Interval bootstrap_mean(std::span<const double> x, double level, int resamples, Rng& rng);

/// The same for mean(a) - mean(b), resampling each group on its own.
Interval bootstrap_mean_difference(std::span<const double> a, std::span<const double> b,
                                   double level, int resamples, Rng& rng);

// ---- The field's statistics for few runs (Agarwal et al., NeurIPS 2021, "Deep RL at the Edge
// of the Statistical Precipice"; the rliable library) ----

/// Interquartile mean: the mean of the values left after dropping floor(n / 4) from each end
/// of the sorted values (scipy's trim_mean(x, 0.25), rliable's IQM); the plain mean for n < 4.
double iqm(std::span<const double> x);

/// Probability of improvement P(X > Y) of one task: the Mann-Whitney U statistic over all
/// pairs of x's and y's runs, divided by the pair count (a tie counts one half).
double probability_of_improvement(std::span<const double> x, std::span<const double> y);

/// Runs of two methods on each of several tasks (a stratum per task; the methods' runs of a
/// task need not pair up).
struct TaskRuns {
  std::vector<double> x, y;
};

/// rliable's P(X > Y) across tasks: the mean over tasks of each task's probability.
double probability_of_improvement(std::span<const TaskRuns> tasks);

/// Its stratified percentile-bootstrap interval: each resample redraws, within every task, x's
/// runs and y's runs with replacement, as rliable's StratifiedBootstrap does.
Interval bootstrap_probability_of_improvement(std::span<const TaskRuns> tasks, double level,
                                              int resamples, Rng& rng);

/// The IQM of scores pooled over tasks (runs[t] the runs of task t, already normalised so the
/// tasks' scales compare) and its stratified bootstrap interval (runs redrawn within each task).
double aggregate_iqm(std::span<const std::vector<double>> runs);
Interval bootstrap_aggregate_iqm(std::span<const std::vector<double>> runs, double level,
                                 int resamples, Rng& rng);

/// A simple power estimate: the runs per method that a two-sided 5% test of mean(x) - mean(y)
/// needs to detect the observed difference with power 0.8, n = 2 (1.96 + 0.84)^2 s^2 / d^2
/// (normal approximation, s the pooled standard deviation, d the observed difference); infinity
/// when d is 0, at least 2.
double seeds_needed(std::span<const double> x, std::span<const double> y);

}  // namespace ocean::bench
