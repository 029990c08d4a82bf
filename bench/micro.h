#pragma once
// Benchmarks of the harness's hot paths, run by `ocean bench`: one PEARL-sized gradient step
// against the bare matrix products it is made of (timed in the same process), and the
// agent + env rollout loop on the cheetah.

namespace ocean::bench {

struct UpdateBench {
  double ms_per_update = 0;  // one ContextAgent::train call
  double gflops = 0;         // its matrix-product FLOPs / its time
  double raw_gflops = 0;     // the same products, bare, back to back
  double fraction = 0;       // gflops / raw_gflops (floor 0.6)
  double gflop_per_update = 0;
  int products = 0;  // matrix products in one update
};

/// PEARL-sized update: meta-batch 16 x 256 transitions, context 100 per task, obs 20, act 6,
/// Gaussian latent 5, networks 300x3, encoder 200x3, SAC v1; `updates` timed after a warm-up.
UpdateBench bench_update(int threads, int updates);

/// Agent + env steps per second on cheetah-vel (PEARL's agent, one thread, stochastic actions).
double bench_rollout(int steps);

}  // namespace ocean::bench
