#include "baselines/context_agent.h"

#include <cmath>
#include <stdexcept>

namespace ocean {

using nn::Var;

namespace {

SacConfig with_latent(SacConfig s, const ContextAgentConfig& c) {
  s.obs_dim = c.obs_dim;
  s.act_dim = c.act_dim;
  s.latent_dim = c.global.sample_width();
  return s;
}

void check_finite(double v, const char* loss) {
  if (!std::isfinite(v))
    throw std::runtime_error(std::string("non-finite ") + loss + " (" + std::to_string(v) + ")");
}

}  // namespace

ContextAgent::ContextAgent(ContextAgentConfig config, Rng& rng)
    : config_(std::move(config)),
      context_dim_(
          context_width(config_.obs_dim, config_.act_dim, config_.use_next_obs_in_context)),
      global_(config_.global, config_.product, context_dim_, config_.encoder_size,
              config_.encoder_depth, config_.sac.lr, rng),
      sac_(with_latent(config_.sac, config_), rng),
      row_(size_t(context_dim_)) {
  obs_z_.resize(1, config_.obs_dim + config_.global.sample_width());
  z_.setZero(1, config_.global.sample_width());
}

void ContextAgent::reset_belief() {
  global_.reset();
}

void ContextAgent::infer_posterior(const nn::Mat& context) {
  global_.infer(context);
}

void ContextAgent::infer_posterior_from_online_context() {
  global_.infer_online();
}

void ContextAgent::start_trajectory(Rng& rng) {
  global_.sample(rng, z_);
  step_ = 0;
}

void ContextAgent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  const int k = config_.z_resample_every;
  if (k > 0 && step_ > 0 && step_ % k == 0) global_.sample(rng, z_);
  ++step_;
  const int O = config_.obs_dim;
  for (int j = 0; j < O; ++j) obs_z_(0, j) = obs[j];
  obs_z_.rightCols(z_.cols()) = z_;
  sac_.act(obs_z_, deterministic, rng, action);
}

void ContextAgent::observe(const float* obs, const float* action, float reward,
                           const float* next_obs, bool, Rng&) {
  write_context_row(obs, action, reward, next_obs, config_.obs_dim, config_.act_dim,
                    config_.use_next_obs_in_context, row_.data());
  global_.observe(row_.data());
}

TrainStats ContextAgent::train(const MetaBatch& batch, Rng& rng) {
  TrainStats stats;
  const int T = batch.tasks, n = batch.context_rows, B = batch.rl_rows;
  nn::Tape<float>& t = tape_;
  t.clear();
  // Global posterior per task: encoder on every context row, product of experts per task; KL
  // term: sum over tasks of KL(q(z|c) || p(z)) (PEARL; paper eq. 7's global KL).
  const GlobalEncoder::Posteriors g = global_.posteriors(t, batch.context, T, n, config_.global_kl);
  const Var kl = g.kl;
  // (T B, latent): one z per task, tiled over its RL rows (PEARL; OCEAN's code does the same
  // for --resample_in_traj, whose resampling is in rollouts only).
  const Var z_rl = t.repeat_rows(global_.space().sample(t, g.q, rng), B);
  // Critic loss with z attached: the encoder learns from it and the KL (PEARL Alg. 1).
  const Var qf = sac_.critic_loss(t, batch.rl, z_rl, z_rl, rng, stats);
  const Var loss = t.add(qf, t.affine(kl, float(config_.kl_lambda)));
  stats["kl"] = t.scalar(kl) / T;
  check_finite(stats["qf_loss"], "qf_loss");
  check_finite(stats["kl"], "kl");
  global_.zero_grad();
  sac_.zero_critic_grads();
  t.backward(loss);
  global_.step(config_.sac.max_grad_norm);
  sac_.step_critics();
  // Policy and V (or alpha) on detached z.
  sac_.actor_step(batch.rl, t.value(z_rl), rng, stats);
  return stats;
}

void ContextAgent::save(BinaryWriter& out) const {
  global_.save(out);
  sac_.save(out);
}

void ContextAgent::load(BinaryReader& in) {
  global_.load(in);
  sac_.load(in);
}

}  // namespace ocean
