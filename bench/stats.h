#pragma once
// Percentile-bootstrap confidence intervals over seeds (Efron & Tibshirani 1993, ch. 13): the
// interval of a mean, and of the difference of two groups' means, each resampled with
// replacement. With few seeds the percentile interval is too narrow (about 0.90 coverage for 10
// normal samples at a nominal 0.95, 0.75 for 3); `ocean report` prints the number of seeds beside
// it.

#include <span>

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

}  // namespace ocean::bench
