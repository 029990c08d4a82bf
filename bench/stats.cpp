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

double iqm(std::span<const double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  const size_t cut = s.size() / 4;
  return mean(std::span<const double>(s).subspan(cut, s.size() - 2 * cut));
}

double probability_of_improvement(std::span<const double> x, std::span<const double> y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("probability of improvement: no runs");
  double wins = 0;
  for (double a : x)
    for (double b : y) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  return wins / (double(x.size()) * double(y.size()));
}

double probability_of_improvement(std::span<const TaskRuns> tasks) {
  if (tasks.empty()) throw std::invalid_argument("probability of improvement: no tasks");
  double sum = 0;
  for (const TaskRuns& t : tasks) sum += probability_of_improvement(t.x, t.y);
  return sum / double(tasks.size());
}

namespace {

// A resample of `x` (n draws with replacement) into `out`.
void resample(std::span<const double> x, Rng& rng, std::vector<double>& out) {
  out.resize(x.size());
  for (double& v : out) v = x[rng.below(x.size())];
}

}  // namespace

Interval bootstrap_probability_of_improvement(std::span<const TaskRuns> tasks, double level,
                                              int resamples, Rng& rng) {
  probability_of_improvement(tasks);  // checks every task has runs of both
  check(tasks[0].x, level, resamples);
  std::vector<double> stats(static_cast<size_t>(resamples));
  std::vector<TaskRuns> drawn(tasks.size());
  for (double& s : stats) {
    for (size_t t = 0; t < tasks.size(); ++t) {
      resample(tasks[t].x, rng, drawn[t].x);
      resample(tasks[t].y, rng, drawn[t].y);
    }
    s = probability_of_improvement(drawn);
  }
  return percentiles(stats, level);
}

double aggregate_iqm(std::span<const std::vector<double>> runs) {
  std::vector<double> all;
  for (const std::vector<double>& r : runs) all.insert(all.end(), r.begin(), r.end());
  return iqm(all);
}

Interval bootstrap_aggregate_iqm(std::span<const std::vector<double>> runs, double level,
                                 int resamples, Rng& rng) {
  if (runs.empty()) throw std::invalid_argument("bootstrap: no tasks");
  for (const std::vector<double>& r : runs) check(r, level, resamples);
  std::vector<double> stats(static_cast<size_t>(resamples));
  std::vector<std::vector<double>> drawn(runs.size());
  for (double& s : stats) {
    for (size_t t = 0; t < runs.size(); ++t) resample(runs[t], rng, drawn[t]);
    s = aggregate_iqm(drawn);
  }
  return percentiles(stats, level);
}

double seeds_needed(std::span<const double> x, std::span<const double> y) {
  if (x.size() < 2 || y.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  auto sum_sq = [](std::span<const double> v, double m) {
    double s = 0;
    for (double a : v) s += (a - m) * (a - m);
    return s;
  };
  const double mx = mean(x), my = mean(y), d = mx - my;
  const double pooled = (sum_sq(x, mx) + sum_sq(y, my)) / double(x.size() + y.size() - 2);  // s^2
  if (d == 0) return std::numeric_limits<double>::infinity();
  const double z = 1.959963984540054 + 0.8416212335729143;  // z_0.975 + z_0.8
  return std::max(2.0, std::ceil(2 * z * z * pooled / (d * d)));
}

}  // namespace ocean::bench
