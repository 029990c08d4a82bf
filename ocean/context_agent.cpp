#include "ocean/context_agent.h"

#include <cmath>
#include <stdexcept>

namespace ocean {

using nn::Var;

namespace {

std::vector<int> encoder_widths(const ContextAgentConfig& c, int in) {
  std::vector<int> w{in};
  for (int i = 0; i < c.encoder_depth; ++i) w.push_back(c.encoder_size);
  w.push_back(c.global.output_width());
  return w;
}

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
      context_dim_(config_.obs_dim * (config_.use_next_obs_in_context ? 2 : 1) + config_.act_dim +
                   1),
      encoder_(encoder_widths(config_, context_dim_), nn::Activation::kRelu, rng, "encoder"),
      encoder_adam_(encoder_.params(), {.lr = config_.sac.lr}),
      sac_(with_latent(config_.sac, config_), rng) {
  obs_z_.resize(1, config_.obs_dim + config_.global.sample_width());
  reset_belief();
  z_.setZero(1, config_.global.sample_width());
}

void ContextAgent::reset_belief() {
  belief_ = config_.global.prior_values<float>();
  online_.clear();
}

void ContextAgent::infer_posterior(const nn::Mat& context) {
  if (context.cols() != context_dim_)
    throw std::invalid_argument("infer_posterior: context rows have " +
                                std::to_string(context.cols()) + " columns, expected " +
                                std::to_string(context_dim_));
  if (context.rows() == 0) return reset_belief();
  encoder_.infer(context, outputs_);  // (n, out)
  infer_tape_.clear();
  const Posterior q = config_.global.product(infer_tape_, infer_tape_.input(outputs_), 1,
                                             int(context.rows()), config_.product);
  belief_ = config_.global.values(infer_tape_, q);
}

void ContextAgent::infer_posterior_from_online_context() {
  const Eigen::Index rows = Eigen::Index(online_.size()) / context_dim_;
  if (rows == 0) return;
  const nn::Mat context = Eigen::Map<const nn::Mat>(online_.data(), rows, context_dim_);
  infer_posterior(context);
}

void ContextAgent::start_trajectory(Rng& rng) {
  config_.global.sample(belief_, rng, z_);
}

void ContextAgent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  if (config_.z_sampling == ZSampling::kPerStep) config_.global.sample(belief_, rng, z_);
  const int O = config_.obs_dim;
  for (int j = 0; j < O; ++j) obs_z_(0, j) = obs[j];
  obs_z_.rightCols(z_.cols()) = z_;
  sac_.act(obs_z_, deterministic, rng, action);
}

void ContextAgent::observe(const float* obs, const float* action, float reward,
                           const float* next_obs, bool, Rng&) {
  online_.insert(online_.end(), obs, obs + config_.obs_dim);
  online_.insert(online_.end(), action, action + config_.act_dim);
  online_.push_back(reward);
  if (config_.use_next_obs_in_context)
    online_.insert(online_.end(), next_obs, next_obs + config_.obs_dim);
}

TrainStats ContextAgent::train(const MetaBatch& batch, Rng& rng) {
  TrainStats stats;
  const int T = batch.tasks, n = batch.context_rows, B = batch.rl_rows;
  nn::Tape<float>& t = tape_;
  t.clear();
  // Global posterior per task: encoder on every context row, product of experts per task.
  const Var outputs = encoder_.forward(t, t.input(batch.context));  // (T n, out)
  const Posterior q = config_.global.product(t, outputs, T, n, config_.product);
  // KL term: sum over tasks of KL(q(z|c) || p(z)) (PEARL; paper eq. 7's global KL).
  const Var kl = t.sum(config_.global.kl_to_prior(t, q));
  Var z_rl;  // (T B, latent): the task's z for each of its RL rows
  if (config_.z_sampling == ZSampling::kPerTrajectory) {
    z_rl = t.repeat_rows(config_.global.sample(t, q, rng), B);
  } else {  // Stochastic PEARL: a fresh z for every transition
    Posterior rep = q;
    for (BlockParams& b : rep.blocks) {
      b.a = t.repeat_rows(b.a, B);
      if (b.b.id >= 0) b.b = t.repeat_rows(b.b, B);
    }
    rep.rows = Eigen::Index(T) * B;
    z_rl = config_.global.sample(t, rep, rng);
  }
  // Critic loss with z attached: the encoder learns from it and the KL (PEARL Alg. 1).
  const Var qf = sac_.critic_loss(t, batch.rl, z_rl, z_rl, rng, stats);
  const Var loss = t.add(qf, t.affine(kl, float(config_.kl_lambda)));
  stats["kl"] = t.scalar(kl) / T;
  check_finite(stats["qf_loss"], "qf_loss");
  check_finite(stats["kl"], "kl");
  encoder_adam_.zero_grad();
  sac_.zero_critic_grads();
  t.backward(loss);
  if (config_.sac.max_grad_norm > 0)
    nn::clip_grad_norm(encoder_adam_.params(), config_.sac.max_grad_norm);
  encoder_adam_.step();
  sac_.step_critics();
  // Policy and V (or alpha) on detached z.
  sac_.actor_step(batch.rl, t.value(z_rl), rng, stats);
  return stats;
}

void ContextAgent::save(BinaryWriter& out) const {
  put_params(out, const_cast<nn::Mlp<float>&>(encoder_).params());
  put_adam(out, encoder_adam_);
  sac_.save(out);
}

void ContextAgent::load(BinaryReader& in) {
  get_params(in, encoder_.params());
  get_adam(in, encoder_adam_);
  sac_.load(in);
}

}  // namespace ocean
