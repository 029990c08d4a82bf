#pragma once
// The interface the harness drives (DESIGN.md): every meta-RL agent — PEARL, Stochastic PEARL,
// OCEAN and its ablations — is an implementation of it, so that collection, training and
// evaluation are the same code for all of them.

#include <map>
#include <string>
#include <vector>

#include "agents/binary_io.h"
#include "agents/nn/rng.h"
#include "agents/replay_buffer.h"

namespace ocean {

/// One gradient step's data: per task of the meta-batch, a context batch and an RL batch.
struct MetaBatch {
  int tasks = 0;         // T
  int context_rows = 0;  // n per task
  int rl_rows = 0;       // B per task
  // Agents that train on trajectories (OCEAN): `rl` holds K whole trajectories per task of
  // trajectory_length L rows each, in order (trajectory i = task * K + k starts at row i L),
  // and rl_index names the T B rows the RL losses use, task-major, drawn from valid steps.
  int trajectory_length = 0;            // L (0: rl holds the T B rows themselves)
  int trajectories_per_task = 0;        // K
  std::vector<int> trajectory_lengths;  // (T K) each trajectory's own length <= L (the rows
                                        // after an early termination are padding); empty: all L
  std::vector<int> rl_index;            // (T B) rows of rl: the RL losses' transitions
  nn::Mat context;                      // (T * n, context_dim), task-major
  TransitionBatch rl;                   // (T * B, ...) or (T * K * L, ...), task-major
};

/// Scalar diagnostics of one gradient step, by name (losses, KL, alpha, ...).
using TrainStats = std::map<std::string, double>;

class MetaAgent {
 public:
  virtual ~MetaAgent() = default;

  /// Belief back to the prior for a new task; the online context is emptied.
  virtual void reset_belief() = 0;
  /// Sets the global posterior from context rows (n, context_dim), e.g. sampled from a task's
  /// context buffer during collection (PEARL's infer_posterior).
  virtual void infer_posterior(const nn::Mat& context) = 0;
  /// Sets the global posterior from the context this agent accumulated online (evaluation).
  virtual void infer_posterior_from_online_context() = 0;
  /// Starts a trajectory: draws z from the current belief, resets any per-episode state.
  virtual void start_trajectory(Rng& rng) = 0;
  /// An action in [-1, 1]^act_dim for obs: a sample, or the mode when `deterministic`.
  virtual void act(const float* obs, bool deterministic, Rng& rng, float* action) = 0;
  /// Records a transition of the current trajectory (online context and belief updates).
  virtual void observe(const float* obs, const float* action, float reward, const float* next_obs,
                       bool terminal, Rng& rng) = 0;

  /// One gradient step on a meta-batch; returns its diagnostics. Throws std::runtime_error
  /// naming the loss if any loss is not finite (before any parameter changes).
  virtual TrainStats train(const MetaBatch& batch, Rng& rng) = 0;

  /// The current global belief's mean and variance per latent number (LatentSpace::moments),
  /// for the spread of beliefs over tasks; false for an agent without one (RL2, ProMP, E-MAML,
  /// OCEAN w/o Global).
  virtual bool belief_moments(std::vector<double>& mean, std::vector<double>& var) const {
    (void)mean, (void)var;
    return false;
  }
  /// Whether the RL batch must hold whole trajectories in order (OCEAN's local encoder).
  virtual bool trains_on_trajectories() const { return false; }
  /// Width of a context row this agent expects.
  virtual int context_dim() const = 0;
  /// Networks, optimiser states and anything else needed to resume bit for bit.
  virtual void save(BinaryWriter& out) const = 0;
  virtual void load(BinaryReader& in) = 0;
};

}  // namespace ocean
