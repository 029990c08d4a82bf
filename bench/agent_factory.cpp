#include "bench/agent_factory.h"

#include <stdexcept>

#include "baselines/context_agent.h"
#include "baselines/maml_agent.h"
#include "baselines/rl2_agent.h"
#include "baselines/sac_agent.h"
#include "baselines/zero_agent.h"
#include "ocean/ocean_agent.h"

namespace ocean::bench {

namespace {

SacConfig sac_config(const Config& c) {
  return SacConfig{.net_size = c.net_size,
                   .net_depth = c.net_depth,
                   .critic = parse_critic(c.critic),
                   .lr = c.lr,
                   .gamma = c.gamma,
                   .tau = c.tau,
                   .reward_scale = c.reward_scale,
                   .policy_mean_reg = c.policy_mean_reg,
                   .policy_std_reg = c.policy_std_reg,
                   .max_grad_norm = c.max_grad_norm};
}

std::unique_ptr<MetaAgent> make_ocean(const Config& c, int obs_dim, int act_dim, Rng& rng) {
  OceanAgentConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.use_next_obs_in_context = c.use_next_obs_in_context;
  if (c.agent != "ocean-no-global") a.global = LatentSpace::from_json(c.latent, "latent");
  a.product = c.product == "weighted" ? Product::kWeighted : Product::kPlain;
  a.global_kl = c.unit_kl ? GlobalKl::kEachContext : GlobalKl::kAggregate;
  a.encoder_size = c.encoder_size;
  a.encoder_depth = c.encoder_depth;
  a.local.kind = c.agent == "ocean-rnn" ? LocalEncoderKind::kLstm : LocalEncoderKind::kVrnn;
  a.local.latent = LatentSpace::from_json(c.local_latent, "local_latent");
  a.local.hidden = c.local_hidden;
  a.local.temporal_resolution = c.temporal_resolution;
  a.local.input = c.tr_input == "block" ? TrInput::kBlock : TrInput::kEvery;
  a.kl_lambda = c.kl_lambda;
  a.sac = sac_config(c);
  return std::make_unique<OceanAgent>(std::move(a), rng);
}

std::unique_ptr<MetaAgent> make_rl2(const Config& c, int obs_dim, int act_dim, Rng& rng) {
  Rl2Config a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.cell = c.rl2_cell == "lstm" ? Rl2Cell::kLstm : Rl2Cell::kGru;
  a.hidden = c.rl2_hidden;
  a.reward_input = c.rl2_reward_input;
  a.init_std = c.rl2_init_std;
  a.lr = c.lr;
  a.gamma = c.gamma;
  a.gae_lambda = c.gae_lambda;
  a.clip = c.rl2_clip;
  a.entropy = c.rl2_entropy;
  a.epochs = c.rl2_epochs;
  a.minibatch = c.rl2_minibatch;
  a.bptt = c.rl2_bptt;
  a.credit = c.rl2_credit == "episode" ? Rl2Credit::kEpisode : Rl2Credit::kTrial;
  a.baseline = c.rl2_baseline == "recurrent" ? Rl2Baseline::kRecurrent : Rl2Baseline::kLinear;
  a.fit_per_task = c.rl2_baseline_fit == "task";
  a.normalize_advantages = c.rl2_normalize_advantages;
  a.zero_boundary_input = c.rl2_boundary_input == "zeros";
  return std::make_unique<Rl2Agent>(a, rng);
}

std::unique_ptr<MetaAgent> make_maml(const Config& c, int obs_dim, int act_dim, Rng& rng) {
  MamlConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.algo = c.agent == "promp" ? MamlAlgo::kProMP : MamlAlgo::kEMaml;
  a.hidden = c.maml_hidden;
  a.depth = c.maml_depth;
  a.init_std = c.maml_init_std;
  a.action_scale = c.maml_action_scale;
  a.meta_batch = c.meta_batch;
  a.rollouts = c.maml_rollouts;
  a.inner_steps = c.maml_inner_steps;
  a.inner_lr = c.maml_inner_lr;
  a.first_order = c.maml_first_order;
  a.task_chunk = c.maml_task_chunk;
  a.gamma = c.gamma;
  a.gae_lambda = c.gae_lambda;
  a.lr = c.lr;
  a.outer_steps = c.promp_steps;
  a.clip = c.promp_clip;
  a.kl_penalty = c.promp_kl_penalty;
  a.trust_region = c.emaml_trust_region;
  a.cg_iters = c.emaml_cg_iters;
  a.backtrack_ratio = c.emaml_backtrack_ratio;
  a.max_backtracks = c.emaml_max_backtracks;
  a.exploration = c.emaml_exploration;
  return std::make_unique<MamlAgent>(a, rng);
}

}  // namespace

bool observes_goal(const Config& c) {
  return c.agent == "sac-oracle";
}

std::unique_ptr<MetaAgent> make_agent(const Config& c, int obs_dim, int act_dim, Rng& rng) {
  if (c.agent.rfind("ocean", 0) == 0) return make_ocean(c, obs_dim, act_dim, rng);
  if (c.agent == "rl2") return make_rl2(c, obs_dim, act_dim, rng);
  if (c.agent == "promp" || c.agent == "emaml") return make_maml(c, obs_dim, act_dim, rng);
  if (c.agent == "zero-action")
    return std::make_unique<ZeroAgent>(act_dim,
                                       context_width(obs_dim, act_dim, c.use_next_obs_in_context));
  if (c.agent == "sac" || c.agent == "sac-oracle")  // the oracle's obs_dim includes the goal
    return std::make_unique<SacAgent>(
        SacAgentConfig{.obs_dim = obs_dim,
                       .act_dim = act_dim,
                       .use_next_obs_in_context = c.use_next_obs_in_context,
                       .sac = sac_config(c)},
        rng);
  ContextAgentConfig a;
  a.obs_dim = obs_dim;
  a.act_dim = act_dim;
  a.use_next_obs_in_context = c.use_next_obs_in_context;
  a.global = LatentSpace::from_json(c.latent, "latent");
  a.product = c.product == "weighted" ? Product::kWeighted : Product::kPlain;
  a.global_kl = c.unit_kl ? GlobalKl::kEachContext : GlobalKl::kAggregate;
  if (c.agent == "pearl")
    a.z_resample_every = 0;
  else if (c.agent == "stochastic-pearl")
    a.z_resample_every = c.stochastic_pearl_resample == "step" ? 1 : c.temporal_resolution;
  else
    throw std::invalid_argument("config key 'agent': unknown agent '" + c.agent + "'");
  a.encoder_size = c.encoder_size;
  a.encoder_depth = c.encoder_depth;
  a.kl_lambda = c.kl_lambda;
  a.sac = sac_config(c);
  return std::make_unique<ContextAgent>(std::move(a), rng);
}

}  // namespace ocean::bench
