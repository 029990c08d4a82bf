#include "bench/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace ocean::bench {
namespace {

// Mean of a resample of `x` (n draws with replacement).
double resample_mean(std::span<const double> x, Rng& rng) {
  double sum = 0;
  for (size_t i = 0; i < x.size(); ++i) sum += x[rng.below(x.size())];
  return sum / double(x.size());
}

// The (1 - level) / 2 and (1 + level) / 2 quantiles of `stats` (sorted in place; linear
// interpolation between order statistics).
Interval percentiles(std::vector<double>& stats, double level) {
  std::sort(stats.begin(), stats.end());
  auto quantile = [&](double q) {
    const double pos = q * double(stats.size() - 1);
    const size_t i = size_t(pos);
    const double frac = pos - double(i);
    return i + 1 < stats.size() ? stats[i] * (1 - frac) + stats[i + 1] * frac : stats[i];
  };
  return {quantile((1 - level) / 2), quantile((1 + level) / 2)};
}

void check(std::span<const double> x, double level, int resamples) {
  if (x.empty()) throw std::invalid_argument("bootstrap: no values");
  if (!(level > 0 && level < 1)) throw std::invalid_argument("bootstrap: level must lie in (0, 1)");
  if (resamples < 2) throw std::invalid_argument("bootstrap: needs at least 2 resamples");
}

}  // namespace

double mean(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double v : x) sum += v;
  return sum / double(x.size());
}

Interval bootstrap_mean(std::span<const double> x, double level, int resamples, Rng& rng) {
  check(x, level, resamples);
  std::vector<double> stats(static_cast<size_t>(resamples));
  for (double& s : stats) s = resample_mean(x, rng);
  return percentiles(stats, level);
}

Interval bootstrap_mean_difference(std::span<const double> a, std::span<const double> b,
                                   double level, int resamples, Rng& rng) {
  check(a, level, resamples);
  check(b, level, resamples);
  std::vector<double> stats(static_cast<size_t>(resamples));
  for (double& s : stats) s = resample_mean(a, rng) - resample_mean(b, rng);
  return percentiles(stats, level);
}

}  // namespace ocean::bench
