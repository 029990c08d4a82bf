#pragma once
// The references that bracket every meta-learner (issue 14): SAC with no latent and no context
// encoder, driven by the same harness (collection, evaluation, metrics, checkpoints).
//  - agent=sac: plain SAC on the robot's observation, the floor of an agent that ignores the task;
//  - agent=sac-oracle: the same SAC on an observation that ends with the active goal of the
//    current sub-task (tasks::Env::set_observe_goal), the ceiling any task inference can reach.
// The agent itself does not know which it is: obs_dim says how wide its observation is.

#include "agents/meta_agent.h"
#include "agents/nn/layers.h"
#include "agents/sac/sac.h"

namespace ocean {

struct SacAgentConfig {
  int obs_dim = 0, act_dim = 0;          // obs_dim includes the goal for the oracle
  bool use_next_obs_in_context = false;  // only the width of the context rows the harness samples
  SacConfig sac;                         // latent_dim is 0
};

class SacAgent : public MetaAgent {
 public:
  SacAgent(SacAgentConfig config, Rng& init_rng);

  // No belief: these do nothing.
  void reset_belief() override {}
  void infer_posterior(const nn::Mat&) override {}
  void infer_posterior_from_online_context() override {}
  void start_trajectory(Rng&) override {}
  void act(const float* obs, bool deterministic, Rng& rng, float* action) override;
  void observe(const float*, const float*, float, const float*, bool, Rng&) override {}
  /// SAC's step on the meta-batch's RL rows (every task's, pooled); the context is unused.
  TrainStats train(const MetaBatch& batch, Rng& rng) override;
  /// The harness samples context rows for every agent; this one ignores them.
  int context_dim() const override { return context_dim_; }
  void save(BinaryWriter& out) const override { sac_.save(out); }
  void load(BinaryReader& in) override { sac_.load(in); }

 private:
  SacAgentConfig config_;
  int context_dim_;
  Sac sac_;
  nn::Mat obs_, no_z_;  // (1, obs_dim) for act; (rows, 0) for train
  nn::Tape<float> tape_;
};

}  // namespace ocean
