#include "tasks/sampling.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace ocean::tasks {

std::vector<int> sample_switch_steps(Rng& rng, int stages, int max_steps, double jitter) {
  if (stages < 1 || max_steps < 2 * stages || !(jitter >= 0) ||
      !(jitter < max_steps / (2.0 * stages))) {
    throw std::invalid_argument(
        "switch steps: need stages >= 1, max_steps >= 2 * stages and "
        "0 <= jitter < max_steps / (2 * stages)");
  }
  std::vector<int> steps;
  for (int k = 1; k < stages; ++k) {
    const double centre = static_cast<double>(max_steps) * k / stages;
    steps.push_back(static_cast<int>(std::lround(centre + rng.uniform(-jitter, jitter))));
  }
  return steps;
}

double sample_log_gamma(Rng& rng, double shape) {
  if (!(shape > 0)) throw std::invalid_argument("Gamma: shape must be positive");
  // Gamma(s) = Gamma(s + 1) * U^(1/s) for s < 1 (Marsaglia and Tsang, section 6).
  const double boost = shape < 1 ? std::log(rng.uniform_open()) / shape : 0.0;
  const double d = (shape < 1 ? shape + 1 : shape) - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  while (true) {
    double x, v;
    do {
      x = rng.normal();
      v = 1.0 + c * x;
    } while (v <= 0);
    v = v * v * v;
    const double u = rng.uniform_open();
    if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return std::log(d * v) + boost;
  }
}

double sample_beta(Rng& rng, double a, double b) {
  const double log_x = sample_log_gamma(rng, a);
  const double log_y = sample_log_gamma(rng, b);
  return 1.0 / (1.0 + std::exp(log_y - log_x));
}

std::vector<int> shuffled_indices(Rng& rng, int n) {
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
  return order;
}

}  // namespace ocean::tasks
