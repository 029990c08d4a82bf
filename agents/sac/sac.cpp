#include "agents/sac/sac.h"

#include <cmath>
#include <stdexcept>

#include "agents/dist/normal.h"

namespace ocean {

using nn::Tape;
using nn::Var;

Critic parse_critic(const std::string& name) {
  if (name == "v") return Critic::kV;
  if (name == "twin_q") return Critic::kTwinQ;
  throw std::invalid_argument("unknown critic '" + name + "' (expected v, twin_q)");
}

namespace {

std::vector<int> widths(int in, int hidden, int depth, int out) {
  std::vector<int> w{in};
  for (int i = 0; i < depth; ++i) w.push_back(hidden);
  w.push_back(out);
  return w;
}

// A target network: a copy of `source` whose parameters are named "target_" + the source's.
nn::Mlp<float> target_copy(nn::Mlp<float>& source) {
  nn::Mlp<float> t = source;
  for (nn::Param<float>* p : t.params()) p->name = "target_" + p->name;
  return t;
}

void check_finite(double v, const char* loss) {
  if (!std::isfinite(v))
    throw std::runtime_error(std::string("non-finite ") + loss + " (" + std::to_string(v) + ")");
}

}  // namespace

Sac::Net::Net(const std::vector<int>& w, Rng& rng, const std::string& name, double lr)
    : mlp(w, nn::Activation::kRelu, rng, name), adam(mlp.params(), {.lr = lr}) {}

Sac::Sac(const SacConfig& c, Rng& rng)
    : config_(c),
      policy_(widths(c.obs_dim + c.latent_dim, c.net_size, c.net_depth, 2 * c.act_dim), rng,
              "policy", c.lr),
      q1_(widths(c.obs_dim + c.act_dim + c.latent_dim, c.net_size, c.net_depth, 1), rng, "qf1",
          c.lr),
      q2_(widths(c.obs_dim + c.act_dim + c.latent_dim, c.net_size, c.net_depth, 1), rng, "qf2",
          c.lr),
      alpha_adam_({}, {.lr = c.lr}),
      target_entropy_(-double(c.act_dim)) {
  if (c.critic == Critic::kV) {
    v_.emplace(widths(c.obs_dim + c.latent_dim, c.net_size, c.net_depth, 1), rng, "vf", c.lr);
    target1_ = target_copy(v_->mlp);  // targets start as copies (REFERENCE.md section 2)
  } else {
    target1_ = target_copy(q1_.mlp);
    target2_ = target_copy(q2_.mlp);
  }
  log_alpha_.name = "log_alpha";
  log_alpha_.value.setZero(1, 1);
  log_alpha_.zero_grad();
  alpha_adam_ = nn::Adam<float>({&log_alpha_}, {.lr = c.lr});
}

double Sac::alpha() const {
  return config_.critic == Critic::kV ? 1.0 : std::exp(double(log_alpha_.value(0, 0)));
}

void Sac::act(const M& obs_z, bool deterministic, Rng& rng, float* action) {
  policy_.mlp.infer(obs_z, act_buf_);  // (1, 2A): mean, log_std
  const int A = config_.act_dim;
  for (int j = 0; j < A; ++j) {
    const double mean = act_buf_(0, j);
    if (deterministic) {
      action[j] = static_cast<float>(std::tanh(mean));
    } else {
      const double log_std =
          std::clamp(double(act_buf_(0, A + j)), dist::kLogStdMin, dist::kLogStdMax);
      action[j] = static_cast<float>(std::tanh(mean + std::exp(log_std) * rng.normal()));
    }
  }
}

Var Sac::policy_sample(Tape<float>& tape, Var obs_z, const M& eps, dist::TanhNormalSample& sample,
                       Var* mean, Var* log_std, bool param_grad) {
  const int A = config_.act_dim;
  const Var out = policy_.mlp.forward(tape, obs_z, param_grad);  // (N, 2A)
  const Var mu = tape.slice_cols(out, 0, A);
  const Var ls =
      tape.clamp(tape.slice_cols(out, A, A), float(dist::kLogStdMin), float(dist::kLogStdMax));
  sample = dist::tanh_normal_rsample(tape, mu, ls, eps);
  if (mean) *mean = mu;
  if (log_std) *log_std = ls;
  return sample.action;
}

Var Sac::critic_loss(Tape<float>& tape, const TransitionBatch& b, Var z, Var z_next, Rng& rng,
                     TrainStats& stats) {
  const Eigen::Index N = b.obs.rows();
  const Var obs = tape.input(b.obs), act = tape.input(b.act), next_obs = tape.input(b.next_obs);
  const Var zn = tape.detach(z_next);
  // Critic target, no gradient (REFERENCE.md section 2):
  //   kV:     y = reward_scale r + (1 - d) gamma Vtarget(s', z)            (PEARL, paper eq. 2)
  //   kTwinQ: y = reward_scale r + (1 - d) gamma [min_i Qtarget_i(s', a', z) - alpha log pi(a'|s')]
  Var next_value;
  if (config_.critic == Critic::kV) {
    next_value = target1_.forward(tape, tape.concat({next_obs, zn}), false);
  } else {
    dist::fill_normal(eps_next_, N, config_.act_dim, rng);
    dist::TanhNormalSample s;
    const Var a_next =
        policy_sample(tape, tape.concat({next_obs, zn}), eps_next_, s, nullptr, nullptr, false);
    const Var in = tape.concat({next_obs, a_next, zn});
    const Var q =
        tape.minimum(target1_.forward(tape, in, false), target2_.forward(tape, in, false));
    next_value = tape.sub(q, tape.affine(s.log_prob, float(alpha())));
  }
  const Var not_done = tape.affine(tape.input(b.terminal), -1.f, 1.f);
  const Var y =
      tape.detach(tape.add(tape.affine(tape.input(b.reward), float(config_.reward_scale)),
                           tape.affine(tape.mul(not_done, next_value), float(config_.gamma))));
  // Q loss = mean (Q1(s, a, z) - y)^2 + mean (Q2(s, a, z) - y)^2; z is not detached (PEARL).
  const Var in = tape.concat({obs, act, z});
  const Var q1 = q1_.mlp.forward(tape, in), q2 = q2_.mlp.forward(tape, in);
  const Var loss =
      tape.add(tape.mean(tape.square(tape.sub(q1, y))), tape.mean(tape.square(tape.sub(q2, y))));
  stats["qf_loss"] = tape.scalar(loss);
  stats["q_mean"] = tape.value(q1).mean();
  stats["q_target_mean"] = tape.value(y).mean();
  return loss;
}

void Sac::zero_critic_grads() {
  q1_.adam.zero_grad();
  q2_.adam.zero_grad();
}

void Sac::step(Net& net, double max_grad_norm) {
  if (max_grad_norm > 0) nn::clip_grad_norm(net.adam.params(), max_grad_norm);
  net.adam.step();
}

void Sac::step_critics() {
  step(q1_, config_.max_grad_norm);
  step(q2_, config_.max_grad_norm);
  if (config_.critic == Critic::kTwinQ) {
    nn::polyak_update(q1_.mlp.params(), target1_.params(), config_.tau);
    nn::polyak_update(q2_.mlp.params(), target2_.params(), config_.tau);
  }
}

void Sac::actor_step(const TransitionBatch& b, const M& z, Rng& rng, TrainStats& stats) {
  const Eigen::Index N = b.obs.rows();
  Tape<float>& t = tape_;
  t.clear();
  const Var obs = t.input(b.obs), zc = t.input(z);
  const Var obs_z = t.concat({obs, zc});
  dist::fill_normal(eps_, N, config_.act_dim, rng);
  dist::TanhNormalSample s;
  Var mean, log_std;
  const Var a = policy_sample(t, obs_z, eps_, s, &mean, &log_std, true);
  // The critics judge the new action; their weights are constants here.
  const Var in = t.concat({obs, a, zc});
  const Var min_q = t.minimum(q1_.mlp.forward(t, in, false), q2_.mlp.forward(t, in, false));
  Var loss, policy_loss;
  if (config_.critic == Critic::kV) {
    // V loss = MSE(V(s, z), min Q(s, a~, z) - log pi(a~|s, z)), target detached (paper eq. 3).
    const Var v = v_->mlp.forward(t, obs_z);
    const Var v_target = t.detach(t.sub(min_q, s.log_prob));
    const Var vf_loss = t.mean(t.square(t.sub(v, v_target)));
    // Policy loss = mean(log pi - min Q) + mean_reg mean(mu^2) + std_reg mean(log sigma^2)
    // (PEARL's SAC v1; the entropy weight is 1).
    policy_loss = t.add(t.mean(t.sub(s.log_prob, min_q)),
                        t.add(t.affine(t.mean(t.square(mean)), float(config_.policy_mean_reg)),
                              t.affine(t.mean(t.square(log_std)), float(config_.policy_std_reg))));
    stats["vf_loss"] = t.scalar(vf_loss);
    check_finite(stats["vf_loss"], "vf_loss");
    loss = t.add(vf_loss, policy_loss);
  } else {
    // Policy loss = mean(alpha log pi - min Q) (SAC v2); alpha is a constant here.
    policy_loss = t.mean(t.sub(t.affine(s.log_prob, float(alpha())), min_q));
    // Alpha loss = -mean(log alpha (log pi + target entropy)), log pi detached (SAC v2 eq. 18).
    const Var target = t.detach(t.affine(s.log_prob, 1.f, float(target_entropy_)));
    const Var alpha_loss = t.neg(t.mean(t.mul(t.param(log_alpha_), target)));
    stats["alpha_loss"] = t.scalar(alpha_loss);
    check_finite(stats["alpha_loss"], "alpha_loss");
    loss = t.add(alpha_loss, policy_loss);
  }
  stats["policy_loss"] = t.scalar(policy_loss);
  stats["log_pi"] = t.value(s.log_prob).mean();
  check_finite(stats["policy_loss"], "policy_loss");

  policy_.adam.zero_grad();
  if (v_) v_->adam.zero_grad();
  log_alpha_.zero_grad();
  t.backward(loss);
  step(policy_, config_.max_grad_norm);
  if (v_) {
    step(*v_, config_.max_grad_norm);
    nn::polyak_update(v_->mlp.params(), target1_.params(), config_.tau);
  } else {
    alpha_adam_.step();
  }
  stats["alpha"] = alpha();
}

nn::ParamList<float> Sac::params() {
  nn::ParamList<float> p = policy_.mlp.params();
  q1_.mlp.params(p);
  q2_.mlp.params(p);
  if (v_) v_->mlp.params(p);
  target1_.params(p);
  if (!v_) target2_.params(p);
  p.push_back(&log_alpha_);
  return p;
}

void Sac::save(BinaryWriter& out) const {
  put_params(out, const_cast<Sac&>(*this).params());
  put_adam(out, policy_.adam);
  put_adam(out, q1_.adam);
  put_adam(out, q2_.adam);
  if (v_) put_adam(out, v_->adam);
  put_adam(out, alpha_adam_);
}

void Sac::load(BinaryReader& in) {
  get_params(in, params());
  get_adam(in, policy_.adam);
  get_adam(in, q1_.adam);
  get_adam(in, q2_.adam);
  if (v_) get_adam(in, v_->adam);
  get_adam(in, alpha_adam_);
}

}  // namespace ocean
