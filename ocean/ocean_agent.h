#pragma once
// The OCEAN agent (paper Sec. 3, Alg. 1-2): SAC on [s, z_global, z_local_t], where z_global is
// PEARL-style task inference over the context (any latent space, weighted product of experts)
// and z_local_t is the local encoder's online belief about the current sub-task. The encoders
// learn from the critic loss plus kl_lambda times the global and local KLs (paper eq. 7); the
// policy sees detached latents; critic targets use z_local_{t+1}.
// Variants: OCEAN (VRNN), OCEAN w/ RNN (LSTM local encoder), OCEAN w/o Global (no global z).

#include <optional>
#include <vector>

#include "agents/meta_agent.h"
#include "agents/sac/sac.h"
#include "ocean/global_encoder.h"
#include "ocean/latent_space.h"
#include "ocean/local_encoder.h"

namespace ocean {

struct OceanAgentConfig {
  int obs_dim = 0, act_dim = 0;
  bool use_next_obs_in_context = false;       // context and local-encoder rows [s, a, r, s']
  std::optional<LatentSpace> global;          // empty: OCEAN w/o Global
  Product product = Product::kWeighted;       // OCEAN: weighted product of experts
  GlobalKl global_kl = GlobalKl::kAggregate;  // kEachContext: OCEAN's --unitkl
  int encoder_size = 200, encoder_depth = 3;  // global encoder MLP
  LocalEncoderConfig local;                   // transition_dim is set from the dims
  double kl_lambda = 0.1;                     // weight of both KLs
  SacConfig sac;                              // latent_dim is set from the spaces
};

class OceanAgent : public MetaAgent {
 public:
  OceanAgent(OceanAgentConfig config, Rng& init_rng);

  void reset_belief() override;
  void infer_posterior(const nn::Mat& context) override;
  void infer_posterior_from_online_context() override;
  void start_trajectory(Rng& rng) override;
  void act(const float* obs, bool deterministic, Rng& rng, float* action) override;
  void observe(const float* obs, const float* action, float reward, const float* next_obs,
               bool terminal, Rng& rng) override;
  TrainStats train(const MetaBatch& batch, Rng& rng) override;
  bool trains_on_trajectories() const override { return true; }
  bool belief_moments(std::vector<double>& mean, std::vector<double>& var) const override {
    if (!global_) return false;
    global_->space().moments(global_->belief(), 0, mean, var);
    return true;
  }
  int context_dim() const override { return context_dim_; }
  void save(BinaryWriter& out) const override;
  void load(BinaryReader& in) override;

  /// Records the encoders' and critics' loss (paper eq. 7: critic loss + kl_lambda (global KL
  /// + local KL)) on the agent's tape; train() back-propagates it. Public for gradient checks.
  nn::Var record_loss(const MetaBatch& batch, Rng& rng, TrainStats& stats);
  nn::Tape<float>& tape() { return tape_; }
  /// The critic's z for s recorded by the last record_loss (one row per drawn RL row: T B
  /// rows, latent width).
  nn::Var tape_z() const { return z_; }
  /// Parameters of the loss of record_loss: global encoder, local encoder, Q networks.
  nn::ParamList<float> loss_params();
  /// The latents the next action uses: z_global (1, wg) and z_local (1, wl).
  const nn::Mat& z_global() const { return z_global_; }
  const nn::Mat& z_local() const { return local_.z(); }
  LocalEncoder& local() { return local_; }
  /// The global latent space in use (null for OCEAN w/o Global).
  LatentSpace* global_space() { return global_ ? &global_->space() : nullptr; }

 private:
  OceanAgentConfig config_;
  int context_dim_;
  std::optional<GlobalEncoder> global_;
  LocalEncoder local_;
  Sac sac_;
  nn::Mat z_global_, obs_z_, feats_, blocks_;  // blocks_: the local encoder's inputs
  std::vector<float> row_;                     // the last transition's context row
  std::vector<float> block_;                   // the transitions of the current tr-block
  int step_ = 0;                               // steps into the current trajectory
  std::vector<int> index_;                     // gather indices for training
  std::vector<int> valid_blocks_;  // trajectories that ended early: their full local blocks
  TransitionBatch valid_rl_;       // the drawn rows the critic and actor train on
  nn::Var z_;                      // the critic's z for those rows on tape_ (rows, latent)
  nn::Tape<float> tape_;
};

}  // namespace ocean
