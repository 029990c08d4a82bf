#pragma once
// The context agent: a global context encoder (per-context MLP, product of experts over a
// task's contexts, a reparameterised sample, its KL to the prior) joined to SAC. PEARL and
// Stochastic PEARL are configurations of it (paper Table 1): a Gaussian global latent with the
// plain product, z drawn once per trajectory (PEARL) or redrawn within it from the same belief
// (Stochastic PEARL); training draws one z per task in both (PEARL Alg. 1).

#include <vector>

#include "agents/meta_agent.h"
#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "agents/sac/sac.h"
#include "ocean/global_encoder.h"
#include "ocean/latent_space.h"

namespace ocean {

struct ContextAgentConfig {
  int obs_dim = 0, act_dim = 0;
  bool use_next_obs_in_context = false;       // context rows [s, a, r, s'] instead of [s, a, r]
  LatentSpace global;                         // the global latent space
  Product product = Product::kPlain;          // PEARL: plain; OCEAN: weighted
  GlobalKl global_kl = GlobalKl::kAggregate;  // kEachContext: OCEAN's --unitkl
  // Rollouts redraw z from the current belief every this many steps (after steps k-1, 2k-1,
  // ...); 0: once per trajectory (PEARL); 1: before every step (Stochastic PEARL, paper Sec. 5);
  // k = temporal_resolution: OCEAN's --resample_in_traj. Training always uses one z per task.
  int z_resample_every = 0;
  int encoder_size = 200, encoder_depth = 3;  // context encoder MLP
  double kl_lambda = 0.1;                     // weight of the global KL (summed over tasks)
  SacConfig sac;                              // latent_dim is set from `global`
};

class ContextAgent : public MetaAgent {
 public:
  ContextAgent(ContextAgentConfig config, Rng& init_rng);

  void reset_belief() override;
  void infer_posterior(const nn::Mat& context) override;
  void infer_posterior_from_online_context() override;
  void start_trajectory(Rng& rng) override;
  void act(const float* obs, bool deterministic, Rng& rng, float* action) override;
  void observe(const float* obs, const float* action, float reward, const float* next_obs,
               bool terminal, Rng& rng) override;
  TrainStats train(const MetaBatch& batch, Rng& rng) override;
  bool belief_moments(std::vector<double>& mean, std::vector<double>& var) const override {
    global_.space().moments(global_.belief(), 0, mean, var);
    return true;
  }
  int context_dim() const override { return context_dim_; }
  void save(BinaryWriter& out) const override;
  void load(BinaryReader& in) override;

  /// The z the next action uses (1, latent width).
  const nn::Mat& z() const { return z_; }
  /// The current belief's parameters.
  const PosteriorValue<float>& belief() const { return global_.belief(); }
  /// The global encoder (its posteriors and KLs, for tests).
  GlobalEncoder& global_encoder() { return global_; }
  Sac& sac() { return sac_; }

 private:
  ContextAgentConfig config_;
  int context_dim_;
  GlobalEncoder global_;
  Sac sac_;
  nn::Mat z_, obs_z_;
  std::vector<float> row_;  // one context row
  int step_ = 0;            // steps into the current trajectory
  nn::Tape<float> tape_;
};

}  // namespace ocean
