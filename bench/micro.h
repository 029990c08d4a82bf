#pragma once
// Benchmarks of the harness's hot paths, run by `ocean bench`: one PEARL-sized gradient step
// against the bare matrix products it is made of (timed in the same process), and the
// agent + env rollout loop on the cheetah; RL2's rollout and PPO update.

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

struct Rl2Bench {
  int trials = 0, trial_steps = 0, epochs = 0, threads = 0;
  double env_steps_per_second = 0;  // the BatchEnv alone, stepped with stored random actions
  double rl2_steps_per_second = 0;  // RL2's policy (act_trials, observe_trials) + the BatchEnv
  double rollout_fraction = 0;      // rl2 / env alone (floor 0.8)
  double update_ms_per_1k = 0;      // one PPO update (all epochs) per 1,000 collected steps
  double raw_ms_per_1k = 0;         // the update's matrix products, bare, per 1,000 steps
  double update_fraction = 0;       // raw / update
};

/// RL2 at rl2.json's (garage's) settings on Cheetah-Multi-Vel as in results/cheetah_multi_vel
/// (10 trials of 3 x 200 steps, GRU 64, 10 epochs of one minibatch): `iterations` iterations'
/// worth of steps for each rollout timing, then updates on the collected trials.
Rl2Bench bench_rl2(int threads, int iterations);

}  // namespace ocean::bench
