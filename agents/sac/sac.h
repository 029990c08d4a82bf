#pragma once
// Soft actor-critic on latent-conditioned inputs, with the two critics of REFERENCE.md section 2:
//  - kV: PEARL's SAC v1 (Haarnoja et al. 2018a): Q1, Q2, V and a Polyak target V; entropy
//    weight fixed at 1 (reward_scale acts as the temperature); policy mean/std regularisers.
//  - kTwinQ: SAC v2 (Haarnoja et al. 2018b), as OCEAN's code: Q1, Q2 and their Polyak targets
//    (copied at the start), learned alpha (log alpha = 0 at the start, target entropy -|A|).
// Networks see [obs, z] (policy, V) or [obs, action, z] (Q). A gradient step has two stages so
// that a context encoder can train through the critic loss (PEARL Alg. 1):
//   1. critic_loss() records the Q loss on the caller's tape, where z may carry gradient into
//      an encoder; the caller adds its own terms (the KL), back-propagates, and calls
//      step_critics();
//   2. actor_step() trains V / alpha and the policy on detached z, on the SAC's own tape.

#include <optional>
#include <string>
#include <vector>

#include "agents/binary_io.h"
#include "agents/dist/tanh_normal.h"
#include "agents/meta_agent.h"
#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "agents/replay_buffer.h"

namespace ocean {

enum class Critic { kV, kTwinQ };

struct SacConfig {
  int obs_dim = 0, act_dim = 0, latent_dim = 0;  // network inputs: obs, action, z
  int net_size = 300;                            // hidden width of every network
  int net_depth = 3;                             // hidden layers of every network
  Critic critic = Critic::kV;                    // which SAC
  double lr = 3e-4;                              // Adam learning rate of every network
  double gamma = 0.99;                           // discount
  double tau = 0.005;                            // Polyak rate of the targets
  double reward_scale = 5.0;                     // y = reward_scale * r + ...
  double policy_mean_reg = 1e-3;                 // kV: weight of mean(mu^2)
  double policy_std_reg = 1e-3;                  // kV: weight of mean(log sigma^2)
  double max_grad_norm = 0.0;                    // per-network gradient clipping (0: off)
};

/// Parses "v" / "twin_q"; throws std::invalid_argument otherwise.
Critic parse_critic(const std::string& name);

class Sac {
 public:
  using M = nn::Mat;
  Sac(const SacConfig& config, Rng& init_rng);

  /// Batch-1 action for a row [obs, z] (1, obs_dim + latent_dim): a draw from the tanh-Normal,
  /// or tanh(mean) when `deterministic`. No allocation after the first call.
  void act(const M& obs_z, bool deterministic, Rng& rng, float* action);

  /// Stage 1: records the critic loss (Q1 and Q2 against their shared target) on `tape`:
  /// batch (N rows), z (N, latent) for s and z_next (N, latent) for s' (both may require grad:
  /// the encoder learns from this loss; the targets see them detached). Adds "qf_loss",
  /// "q_mean" to stats. Returns the (1, 1) loss.
  nn::Var critic_loss(nn::Tape<float>& tape, const TransitionBatch& batch, nn::Var z,
                      nn::Var z_next, Rng& rng, TrainStats& stats);
  /// Zeroes the critics' gradients (before the caller's backward).
  void zero_critic_grads();
  /// Clips and applies the critics' gradients; for kTwinQ also moves their targets.
  void step_critics();
  /// Stage 2: V (kV) or alpha (kTwinQ) and the policy on detached z (N, latent), on the SAC's
  /// own tape. Throws std::runtime_error naming the loss if one is not finite (before stepping).
  void actor_step(const TransitionBatch& batch, const M& z, Rng& rng, TrainStats& stats);

  const SacConfig& config() const { return config_; }
  /// Current entropy weight (1 for kV).
  double alpha() const;
  /// Every parameter, for checkpoints and tests.
  nn::ParamList<float> params();
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  struct Net {
    nn::Mlp<float> mlp;
    nn::Adam<float> adam;
    Net(const std::vector<int>& widths, Rng& rng, const std::string& name, double lr);
  };
  static void step(Net& net, double max_grad_norm);
  nn::Var policy_sample(nn::Tape<float>& tape, nn::Var obs_z, const M& eps,
                        dist::TanhNormalSample& sample, nn::Var* mean, nn::Var* log_std,
                        bool param_grad);

  SacConfig config_;
  Net policy_, q1_, q2_;
  std::optional<Net> v_;              // kV only
  nn::Mlp<float> target1_, target2_;  // kV: target V in target1_; kTwinQ: target Q1, Q2
  nn::Param<float> log_alpha_;
  nn::Adam<float> alpha_adam_;
  double target_entropy_;

  nn::Tape<float> tape_;                                       // stage 2
  M eps_, eps_next_, obs_z_, obs_a_z_, next_obs_z_, act_buf_;  // reused buffers
};

}  // namespace ocean
