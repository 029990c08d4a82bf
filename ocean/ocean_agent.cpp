#include "ocean/ocean_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocean {

using nn::Var;

namespace {

int context_width(const OceanAgentConfig& c) {
  return ocean::context_width(c.obs_dim, c.act_dim, c.use_next_obs_in_context);
}

LocalEncoderConfig local_config(LocalEncoderConfig l, const OceanAgentConfig& c) {
  l.transition_dim = context_width(c);
  l.lr = c.sac.lr;
  return l;
}

SacConfig sac_config(SacConfig s, const OceanAgentConfig& c) {
  s.obs_dim = c.obs_dim;
  s.act_dim = c.act_dim;
  s.latent_dim = (c.global ? c.global->sample_width() : 0) + c.local.latent.sample_width();
  return s;
}

std::optional<GlobalEncoder> make_global(const OceanAgentConfig& c, Rng& rng) {
  if (!c.global) return std::nullopt;
  return GlobalEncoder(*c.global, c.product, context_width(c), c.encoder_size, c.encoder_depth,
                       c.sac.lr, rng);
}
void check_finite(double v, const char* loss) {
  if (!std::isfinite(v))
    throw std::runtime_error(std::string("non-finite ") + loss + " (" + std::to_string(v) + ")");
}

}  // namespace

OceanAgent::OceanAgent(OceanAgentConfig config, Rng& rng)
    : config_(std::move(config)),
      context_dim_(context_width(config_)),
      global_(make_global(config_, rng)),
      local_(local_config(config_.local, config_), rng),
      sac_(sac_config(config_.sac, config_), rng) {
  row_.resize(size_t(context_dim_));
  obs_z_.resize(1, config_.obs_dim + sac_.config().latent_dim);
  z_global_.setZero(1, config_.global ? config_.global->sample_width() : 0);
  reset_belief();
  Rng start(0);
  local_.reset(start);
}

void OceanAgent::reset_belief() {
  if (global_) global_->reset();
}

void OceanAgent::infer_posterior(const nn::Mat& context) {
  if (global_) global_->infer(context);
}

void OceanAgent::infer_posterior_from_online_context() {
  if (global_) global_->infer_online();
}

void OceanAgent::start_trajectory(Rng& rng) {
  if (global_) global_->sample(rng, z_global_);
  local_.reset(rng);  // the local belief starts from the prior every episode
  block_.clear();
  step_ = 0;
}

void OceanAgent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  const int O = config_.obs_dim, G = int(z_global_.cols());
  for (int j = 0; j < O; ++j) obs_z_(0, j) = obs[j];
  obs_z_.middleCols(O, G) = z_global_;
  obs_z_.rightCols(local_.latent_width()) = local_.z();
  sac_.act(obs_z_, deterministic, rng, action);
}

void OceanAgent::observe(const float* obs, const float* action, float reward, const float* next_obs,
                         bool, Rng& rng) {
  write_context_row(obs, action, reward, next_obs, config_.obs_dim, config_.act_dim,
                    config_.use_next_obs_in_context, row_.data());
  if (global_) global_->observe(row_.data());
  const int tr = config_.local.temporal_resolution;
  if (config_.local.input == TrInput::kBlock || (step_ + 1) % tr == 0)
    block_.insert(block_.end(), row_.begin(), row_.end());
  ++step_;
  if (step_ % tr == 0) {  // the next step starts a new block: refresh the local latent
    local_.step(block_.data(), rng);
    block_.clear();
  }
}

nn::ParamList<float> OceanAgent::loss_params() {
  nn::ParamList<float> p = global_ ? global_->params() : nn::ParamList<float>{};
  for (nn::Param<float>* q : local_.params()) p.push_back(q);
  nn::ParamList<float> all = sac_.params();  // policy, then Q1 and Q2
  const size_t policy = 2 * size_t(config_.sac.net_depth + 1), q = policy;
  p.insert(p.end(), all.begin() + long(policy), all.begin() + long(policy + 2 * q));
  return p;
}

Var OceanAgent::record_loss(const MetaBatch& b, Rng& rng, TrainStats& stats) {
  const int T = b.tasks, L = b.trajectory_length, K = b.trajectories_per_task, B = b.rl_rows;
  if (L <= 0 || K <= 0 || b.rl.obs.rows() != Eigen::Index(T) * K * L)
    throw std::invalid_argument("OCEAN trains on whole trajectories: the batch has none");
  const int N = T * K, tr = config_.local.temporal_resolution;
  const int S = L / tr;  // blocks consumed; entries 0..S cover every step and next step
  const std::vector<int>& lengths = b.trajectory_lengths;
  if (!lengths.empty() && int(lengths.size()) != N)
    throw std::invalid_argument("OCEAN: the batch needs one length per trajectory");
  if (B <= 0 || int(b.rl_index.size()) != T * B)
    throw std::invalid_argument("OCEAN: the batch needs rl_rows drawn rows per task");
  bool padded = false;  // some trajectory ended early: mask its padding
  for (const int len : lengths) {
    if (len < 1 || len > L)
      throw std::invalid_argument("OCEAN: a trajectory length is out of range");
    padded |= len < L;
  }
  // A drawn row must be a valid step of one of its own task's trajectories.
  for (int n = 0; n < T * B; ++n) {
    const int r = b.rl_index[size_t(n)], i = r / L;
    if (r < 0 || i / K != n / B || r % L >= (lengths.empty() ? L : lengths[size_t(i)]))
      throw std::invalid_argument("OCEAN: a drawn RL row is not a valid step of its task");
  }
  nn::Tape<float>& t = tape_;
  t.clear();

  // Local encoder over every trajectory in order (backpropagation through time).
  const TransitionBatch& rl = b.rl;
  feats_.resize(rl.obs.rows(), context_dim_);
  for (Eigen::Index r = 0; r < rl.obs.rows(); ++r)
    write_context_row(&rl.obs(r, 0), &rl.act(r, 0), rl.task_reward(r, 0), &rl.next_obs(r, 0),
                      config_.obs_dim, config_.act_dim, config_.use_next_obs_in_context,
                      &feats_(r, 0));
  // feats_: (N L, transition_dim), trajectory-major. Input c_j of trajectory i is its block of
  // tr transitions side by side (kBlock: rows i L + j tr .. + tr - 1, contiguous in the
  // row-major matrix) or the block's last transition (kEvery): row j N + i of blocks_.
  if (S < 1)
    throw std::invalid_argument("OCEAN: trajectories shorter than the temporal resolution");
  const bool block = config_.local.input == TrInput::kBlock;
  const int width = local_.input_dim();
  blocks_.resize(S * N, width);
  for (int j = 0; j < S; ++j)
    for (int i = 0; i < N; ++i)
      std::copy_n(&feats_(i * L + j * tr + (block ? 0 : tr - 1), 0), width, &blocks_(j * N + i, 0));
  // Block j counts only if it lies inside the trajectory; padding never reaches the latents
  // of real steps (causality), and no drawn row is padding, so only the KL needs masking.
  valid_blocks_.clear();
  if (padded)
    for (const int len : lengths) valid_blocks_.push_back(len / tr);
  const LocalEncoder::Run run = local_.run(t, t.input(blocks_), S, rng, valid_blocks_);
  // Drawn step s of trajectory i uses entry floor(s / tr); its next state entry
  // floor((s + 1) / tr). Entries are step-major: entry j of trajectory i is row j N + i.
  index_.resize(size_t(T) * size_t(B));
  for (size_t n = 0; n < index_.size(); ++n) {
    const int r = b.rl_index[n];
    index_[n] = std::min((r % L) / tr, S) * N + r / L;
  }
  const Var z_local = t.gather_rows(run.entries, index_);
  for (size_t n = 0; n < index_.size(); ++n) {
    const int r = b.rl_index[n];
    index_[n] = std::min((r % L + 1) / tr, S) * N + r / L;
  }
  const Var z_local_next = t.gather_rows(run.entries, index_);
  // Local KL: per task the mean over its trajectories of sum_j KL(q_j || p_j) (eq. 6; OCEAN's
  // code sums over them, the same at K = 1).
  const Var kl_local = t.affine(t.sum(run.kl), 1.f / float(K));

  Var z = z_local, z_next = z_local_next, kl = kl_local;
  if (global_) {
    const GlobalEncoder::Posteriors g =
        global_->posteriors(t, b.context, T, b.context_rows, config_.global_kl);
    const Var kl_global = g.kl;  // sum over tasks
    const Var z_global = t.repeat_rows(global_->space().sample(t, g.q, rng), B);
    z = t.concat({z_global, z_local});
    z_next = t.concat({z_global, z_local_next});
    kl = t.add(kl_global, kl_local);
    stats["kl_global"] = t.scalar(kl_global) / T;
  }
  stats["kl_local"] = t.scalar(kl_local) / T;
  // The critic and the actor train on the drawn rows: B per task, as PEARL's batch.
  valid_rl_.gather_rows(rl, b.rl_index);
  // Paper eq. 7: critic loss + kl_lambda (global KL + local KL).
  z_ = z;
  const Var qf = sac_.critic_loss(t, valid_rl_, z, z_next, rng, stats);
  stats["kl"] = t.scalar(kl) / T;
  return t.add(qf, t.affine(kl, float(config_.kl_lambda)));
}

TrainStats OceanAgent::train(const MetaBatch& batch, Rng& rng) {
  TrainStats stats;
  const Var loss = record_loss(batch, rng, stats);
  check_finite(stats["qf_loss"], "qf_loss");
  check_finite(stats["kl"], "kl");
  if (global_) global_->zero_grad();
  local_.adam().zero_grad();
  sac_.zero_critic_grads();
  tape_.backward(loss);
  const double clip = config_.sac.max_grad_norm;
  if (global_) global_->step(clip);
  if (clip > 0) nn::clip_grad_norm(local_.adam().params(), clip);
  local_.adam().step();
  sac_.step_critics();
  // V (or alpha) and the policy see the critic's z for s, detached.
  sac_.actor_step(valid_rl_, tape_.value(z_), rng, stats);
  return stats;
}

void OceanAgent::save(BinaryWriter& out) const {
  if (global_) global_->save(out);
  local_.save(out);
  sac_.save(out);
}

void OceanAgent::load(BinaryReader& in) {
  if (global_) global_->load(in);
  local_.load(in);
  sac_.load(in);
}

}  // namespace ocean
