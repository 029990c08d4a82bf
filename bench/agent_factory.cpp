#include "bench/agent_factory.h"

#include <stdexcept>

#include "ocean/context_agent.h"

namespace ocean::bench {

std::unique_ptr<MetaAgent> make_agent(const Config& c, int obs_dim, int act_dim, Rng& rng) {
  ContextAgentConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.use_next_obs_in_context = c.use_next_obs_in_context;
  a.global = LatentSpace::from_json(c.latent, "latent");
  a.product = c.product == "weighted" ? Product::kWeighted : Product::kPlain;
  if (c.agent == "pearl")
    a.z_sampling = ZSampling::kPerTrajectory;
  else if (c.agent == "stochastic-pearl")
    a.z_sampling = ZSampling::kPerStep;
  else
    throw std::invalid_argument("config key 'agent': unknown agent '" + c.agent + "'");
  a.encoder_size = c.encoder_size;
  a.encoder_depth = c.encoder_depth;
  a.kl_lambda = c.kl_lambda;
  a.sac = SacConfig{.net_size = c.net_size,
                    .net_depth = c.net_depth,
                    .critic = parse_critic(c.critic),
                    .lr = c.lr,
                    .gamma = c.gamma,
                    .tau = c.tau,
                    .reward_scale = c.reward_scale,
                    .policy_mean_reg = c.policy_mean_reg,
                    .policy_std_reg = c.policy_std_reg,
                    .max_grad_norm = c.max_grad_norm};
  return std::make_unique<ContextAgent>(std::move(a), rng);
}

}  // namespace ocean::bench
