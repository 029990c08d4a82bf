// The random draws task families make, each from an explicit Rng so that a seed gives the same task
// set with any compiler and standard library.
#pragma once

#include <cstdint>
#include <vector>

#include "agents/nn/rng.h"

namespace ocean::tasks {

// Switch steps of a task with `stages` goals in an episode of max_steps steps (OCEAN): switch k
// (k = 1 .. stages - 1) is round(max_steps * k / stages + U(-jitter, jitter)), e.g. 500 steps and
// 3 stages give [166.7, 333.3] + U(+-jitter). Requires 0 <= jitter < max_steps / (2 * stages), so
// the steps are strictly increasing and >= 1.
std::vector<int> sample_switch_steps(Rng& rng, int stages, int max_steps, double jitter);

// A Gamma(shape, 1) draw returned as its logarithm (so that tiny draws of shapes < 1 do not
// underflow): Marsaglia and Tsang's method (2000), boosted by U^(1/shape) for shape < 1.
double sample_log_gamma(Rng& rng, double shape);

// A Beta(a, b) draw, X / (X + Y) for X ~ Gamma(a), Y ~ Gamma(b), computed from their logarithms.
double sample_beta(Rng& rng, double a, double b);

// Fisher-Yates shuffle of [0, n).
std::vector<int> shuffled_indices(Rng& rng, int n);

}  // namespace ocean::tasks
