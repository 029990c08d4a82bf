#include "baselines/sac_agent.h"

#include <cmath>
#include <stdexcept>

namespace ocean {

namespace {

SacConfig without_latent(SacConfig s, const SacAgentConfig& c) {
  s.obs_dim = c.obs_dim;
  s.act_dim = c.act_dim;
  s.latent_dim = 0;
  return s;
}

}  // namespace

SacAgent::SacAgent(SacAgentConfig config, Rng& rng)
    : config_(std::move(config)),
      context_dim_(
          context_width(config_.obs_dim, config_.act_dim, config_.use_next_obs_in_context)),
      sac_(without_latent(config_.sac, config_), rng),
      obs_(1, config_.obs_dim) {}

void SacAgent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  for (int j = 0; j < config_.obs_dim; ++j) obs_(0, j) = obs[j];
  sac_.act(obs_, deterministic, rng, action);
}

TrainStats SacAgent::train(const MetaBatch& batch, Rng& rng) {
  TrainStats stats;
  no_z_.resize(batch.rl.obs.rows(), 0);
  nn::Tape<float>& t = tape_;
  t.clear();
  // SAC v1 / v2 critic loss (sac.h), then the actor; no encoder, so nothing else trains on it.
  const nn::Var z = t.input(no_z_);
  const nn::Var qf = sac_.critic_loss(t, batch.rl, z, z, rng, stats);
  if (!std::isfinite(stats["qf_loss"]))
    throw std::runtime_error("non-finite qf_loss (" + std::to_string(stats["qf_loss"]) + ")");
  sac_.zero_critic_grads();
  t.backward(qf);
  sac_.step_critics();
  sac_.actor_step(batch.rl, no_z_, rng, stats);
  return stats;
}

}  // namespace ocean
