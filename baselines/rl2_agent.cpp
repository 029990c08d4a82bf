#include "baselines/rl2_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ocean {

using nn::Axis;
using nn::Var;

namespace {

constexpr double kLogStdFloor = -13.815510557964274;  // log(1e-6)
constexpr double kLog2Pi = 1.8378770664093453;

void check_finite(double v, const char* loss) {
  if (!std::isfinite(v))
    throw std::runtime_error(std::string("non-finite ") + loss + " (" + std::to_string(v) + ")");
}

// One step of the policy's (value == false) or the value function's cell: (x, h, c) -> (h, c).
template <class T>
void cell_step(nn::Tape<T>& tape, Rl2Net<T>& net, bool value, Var x, Var& h, Var& c) {
  if (net.cell == Rl2Cell::kGru) {
    h = (value ? net.value_gru : net.gru).forward(tape, x, h);
  } else {
    Var h2, c2;
    (value ? net.value_lstm : net.lstm).forward(tape, x, h, c, h2, c2);
    h = h2;
    c = c2;
  }
}

}  // namespace

template <class T>
Rl2Net<T>::Rl2Net(const Rl2Config& config, Rng& rng)
    : cell(config.cell), has_value(config.baseline == Rl2Baseline::kRecurrent) {
  const int in = config.obs_dim + config.act_dim + 2, H = config.hidden;
  auto make_cell = [&](nn::GruCell<T>& g, nn::LstmCell<T>& l, const std::string& name) {
    if (cell == Rl2Cell::kGru)
      g = nn::GruCell<T>(in, H, rng, name);
    else
      l = nn::LstmCell<T>(in, H, rng, name);
  };
  make_cell(gru, lstm, "rl2/policy_cell");
  if (cell == Rl2Cell::kLstm) lstm.set_forget_bias(T(1));  // ProMP's TF LSTMCell
  head = nn::Linear<T>(H, config.act_dim, true, rng, "rl2/policy_head");
  log_std.name = "rl2/log_std";
  log_std.value.setConstant(1, config.act_dim, T(std::log(config.init_std)));
  if (has_value) {
    make_cell(value_gru, value_lstm, "rl2/value_cell");
    if (cell == Rl2Cell::kLstm) value_lstm.set_forget_bias(T(1));
    value_head = nn::Linear<T>(H, 1, true, rng, "rl2/value_head");
  }
}

template <class T>
nn::ParamList<T> Rl2Net<T>::params() {
  nn::ParamList<T> p;
  p.reserve(13);  // cell 4, head 2, log-std 1, value cell 4, value head 2 (and no GCC 12
                  // -Wstringop-overflow false alarm)
  if (cell == Rl2Cell::kGru)
    gru.params(p);
  else
    lstm.params(p);
  head.params(p);
  p.push_back(&log_std);
  if (has_value) {
    if (cell == Rl2Cell::kGru)
      value_gru.params(p);
    else
      value_lstm.params(p);
    value_head.params(p);
  }
  return p;
}

template <class T>
Var rl2_sequence(nn::Tape<T>& tape, Rl2Net<T>& net, bool value, Var x, int M, int Lm, int bptt) {
  const int H = net.cell == Rl2Cell::kGru ? net.gru.hidden() : net.lstm.hidden();
  Var h = tape.fill(M, H, T(0)), c = tape.fill(M, H, T(0));
  std::vector<Var> outs(static_cast<size_t>(Lm));
  for (int t = 0; t < Lm; ++t) {
    cell_step(tape, net, value, tape.slice_rows(x, Eigen::Index(t) * M, M), h, c);
    outs[size_t(t)] = h;
    if (bptt > 0 && (t + 1) % bptt == 0) {  // truncated BPTT: the carry has no gradient
      h = tape.detach(h);
      c = tape.detach(c);
    }
  }
  return (value ? net.value_head : net.head).forward(tape, tape.concat_rows(outs));  // (Lm*M, .)
}

template <class T>
Var rl2_log_std(nn::Tape<T>& tape, Rl2Net<T>& net) {
  return tape.clamp(tape.param(net.log_std), T(kLogStdFloor), T(20));
}

template <class T>
Var rl2_log_prob(nn::Tape<T>& tape, Var mean, Var act, Var log_std) {
  const double A = double(tape.value(mean).cols());
  Var z = tape.mul(tape.sub(act, mean), tape.exp(tape.neg(log_std)));  // (R, A)
  Var q = tape.affine(tape.sum(tape.square(z), Axis::kCols), T(-0.5), T(-0.5 * A * kLog2Pi));
  return tape.sub(q, tape.sum(log_std));  // (R, 1)
}

template <class T>
Var rl2_ppo_loss(nn::Tape<T>& tape, Rl2Net<T>& net, const Rl2Config& config, const PpoInputs<T>& in,
                 TrainStats* stats) {
  const double count = std::max<double>(1.0, double(in.mask.sum()));
  const double A = double(in.act.cols());
  Var x = tape.input(in.x), mask = tape.input(in.mask), adv = tape.input(in.adv);
  // Policy: PPO eq. 7, min(r A, clip(r, 1 - eps, 1 + eps) A), r = pi(a|h) / pi_old(a|h).
  Var mean = rl2_sequence(tape, net, false, x, in.M, in.Lm, config.bptt);
  Var log_std = rl2_log_std(tape, net);
  Var logp = rl2_log_prob(tape, mean, tape.input(in.act), log_std);
  Var ratio = tape.exp(tape.sub(logp, tape.input(in.old_logp)));
  Var surr = tape.minimum(tape.mul(ratio, adv),
                          tape.mul(tape.clamp(ratio, T(1 - config.clip), T(1 + config.clip)), adv));
  Var objective = tape.sum(tape.mul(surr, mask));
  Var loss = tape.affine(objective, T(-1.0 / count));
  // Entropy of the Gaussian: sum(log std) + A/2 log(2 pi e).
  Var entropy = tape.affine(tape.sum(log_std), T(1), T(0.5 * A * (kLog2Pi + 1)));
  if (config.entropy > 0) loss = tape.sub(loss, tape.affine(entropy, T(config.entropy)));
  double value_loss = 0;
  if (net.has_value) {  // the recurrent value function regresses the returns
    Var v = rl2_sequence(tape, net, true, x, in.M, in.Lm, config.bptt);
    Var err = tape.sum(tape.mul(tape.square(tape.sub(v, tape.input(in.ret))), mask));
    Var vl = tape.affine(err, T(1.0 / count));
    value_loss = double(tape.scalar(vl));
    loss = tape.add(loss, vl);
  }
  if (stats) {
    const auto& r = tape.value(ratio);
    const auto& lp = tape.value(logp);
    double clipped = 0, kl = 0;
    for (Eigen::Index i = 0; i < r.rows(); ++i) {
      if (in.mask(i, 0) == T(0)) continue;
      clipped += std::abs(double(r(i, 0)) - 1) > config.clip ? 1 : 0;
      kl += double(in.old_logp(i, 0)) - double(lp(i, 0));
    }
    (*stats)["policy_loss"] += -double(tape.scalar(objective)) / count;
    (*stats)["entropy"] += double(tape.scalar(entropy));
    (*stats)["clip_fraction"] += clipped / count;
    (*stats)["approx_kl"] += kl / count;
    if (net.has_value) (*stats)["value_loss"] += value_loss;
  }
  return loss;
}

#define OCEAN_RL2_INSTANTIATE(T)                                                                \
  template struct Rl2Net<T>;                                                                    \
  template Var rl2_sequence<T>(nn::Tape<T>&, Rl2Net<T>&, bool, Var, int, int, int);             \
  template Var rl2_log_std<T>(nn::Tape<T>&, Rl2Net<T>&);                                        \
  template Var rl2_log_prob<T>(nn::Tape<T>&, Var, Var, Var);                                    \
  template Var rl2_ppo_loss<T>(nn::Tape<T>&, Rl2Net<T>&, const Rl2Config&, const PpoInputs<T>&, \
                               TrainStats*);
OCEAN_RL2_INSTANTIATE(float)
OCEAN_RL2_INSTANTIATE(double)
#undef OCEAN_RL2_INSTANTIATE

Rl2Agent::Rl2Agent(Rl2Config config, Rng& rng)
    : config_(config),
      in_(config.obs_dim + config.act_dim + 2),
      net_(config_, rng),
      adam_(net_.params(), {.lr = config.lr}) {
  begin_trials(1);
}

void Rl2Agent::begin_trials(int n) {
  h_.setZero(n, config_.hidden);
  c_.setZero(n, config_.hidden);
  x_.setZero(n, in_);
  trial_started_ = false;
}

void Rl2Agent::act_trials(const float* obs, bool deterministic, Rng& rng, float* actions) {
  const int n = int(x_.rows()), O = config_.obs_dim, A = config_.act_dim;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < O; ++j) x_(i, j) = obs[i * O + j];
  tape_.clear();
  Var h = tape_.input(h_), c = tape_.input(c_);
  cell_step(tape_, net_, false, tape_.input(x_), h, c);
  Var mean = net_.head.forward(tape_, h, false);
  h_ = tape_.value(h);
  if (config_.cell == Rl2Cell::kLstm) c_ = tape_.value(c);
  const nn::Mat& mu = tape_.value(mean);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < A; ++j) {
      const double sd = std::exp(std::max(double(net_.log_std.value(0, j)), kLogStdFloor));
      const float a = deterministic ? mu(i, j) : float(mu(i, j) + sd * rng.normal());
      actions[i * A + j] = a;
      x_(i, O + j) = a;  // the next step's previous-action input
    }
}

void Rl2Agent::observe_trials(const float* rewards, const uint8_t* episode_end) {
  const int O = config_.obs_dim, A = config_.act_dim;
  for (int i = 0; i < int(x_.rows()); ++i) {
    x_(i, O + A) = config_.reward_input ? rewards[i] : 0.0f;
    x_(i, O + A + 1) = episode_end[i] ? 1.0f : 0.0f;
    if (episode_end[i] && config_.zero_boundary_input) x_.row(i).segment(O, A + 2).setZero();
  }
}

void Rl2Agent::start_trajectory(Rng&) {
  const int O = config_.obs_dim, A = config_.act_dim;
  if (!trial_started_) return;
  if (config_.zero_boundary_input)
    x_.row(0).segment(O, A + 2).setZero();
  else
    x_(0, O + A + 1) = 1.0f;
}

void Rl2Agent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  act_trials(obs, deterministic, rng, action);
  for (int j = 0; j < config_.act_dim; ++j) action[j] = std::clamp(action[j], -1.0f, 1.0f);
  trial_started_ = true;
}

void Rl2Agent::observe(const float*, const float*, float reward, const float*, bool terminal,
                       Rng&) {
  const uint8_t end = terminal ? 1 : 0;
  observe_trials(&reward, &end);
}

TrainStats Rl2Agent::train(const MetaBatch&, Rng&) {
  throw std::logic_error("rl2 trains on-policy on trials (train_trials), not on a MetaBatch");
}

void Rl2Agent::prepare(const TrialBatch& b) {
  batch_ = &b;
  const int N = b.trials, L = b.length, O = config_.obs_dim, A = config_.act_dim;
  const size_t R = size_t(N) * size_t(L);
  xin_.setZero(N * L, in_);
  t_feature_.assign(R, 0);
  std::vector<uint8_t> cut(R, uint8_t(0));
  for (int n = 0; n < N; ++n)
    for (int t = 0; t < b.steps[size_t(n)]; ++t) {
      const int r = n * L + t;
      xin_.row(r).head(O) = b.obs.row(r);
      const bool boundary = config_.zero_boundary_input && b.episode_step[size_t(r)] == 0;
      if (t > 0 && !boundary) {  // else the zeros of the reset observation
        xin_.row(r).segment(O, A) = b.act.row(r - 1);
        xin_(r, O + A) = config_.reward_input ? b.reward[size_t(r - 1)] : 0.0f;
        xin_(r, O + A + 1) = b.episode_end[size_t(r - 1)] ? 1.0f : 0.0f;
      }
      const bool episode = config_.credit == Rl2Credit::kEpisode;
      t_feature_[size_t(r)] = episode ? b.episode_step[size_t(r)] : t;
      cut[size_t(r)] = episode ? b.episode_end[size_t(r)] : 0;
    }
  old_logp_.assign(R, 0.0f);
  value_.assign(R, 0.0f);
  adv_.assign(R, 0.0f);
  ret_.assign(R, 0.0f);
  evaluate_batch();

  auto per_trial = [&](int n, auto&& f) {
    const size_t o = size_t(n) * size_t(L), T = size_t(b.steps[size_t(n)]);
    f(std::span(b.reward).subspan(o, T), std::span(value_).subspan(o, T),
      std::span(cut).subspan(o, T), std::span(adv_).subspan(o, T), std::span(ret_).subspan(o, T));
  };
  // Groups: per task (ProMP's per-task baseline fit and advantage normalisation) or the batch.
  std::vector<std::vector<int>> groups;
  auto rows_of = [&](bool by_task) {
    groups.clear();
    std::vector<int> key(static_cast<size_t>(N), 0);
    int k = 0;
    if (by_task) {
      std::vector<int> tasks(b.task.begin(), b.task.end());
      std::sort(tasks.begin(), tasks.end());
      tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
      for (int n = 0; n < N; ++n)
        key[size_t(n)] =
            int(std::lower_bound(tasks.begin(), tasks.end(), b.task[size_t(n)]) - tasks.begin());
      k = int(tasks.size());
    } else {
      k = 1;
    }
    groups.resize(size_t(k));
    for (int n = 0; n < N; ++n)
      for (int t = 0; t < b.steps[size_t(n)]; ++t)
        groups[size_t(key[size_t(n)])].push_back(n * L + t);
  };
  if (config_.baseline == Rl2Baseline::kLinear) {  // fit on the returns, then predict in-sample
    for (int n = 0; n < N; ++n)
      per_trial(n, [&](auto r, auto v, auto c, auto a, auto ret) {
        discounted_gae(r, v, c, config_.gamma, config_.gae_lambda, a, ret);
      });
    rows_of(config_.fit_per_task);
    const double features = 2.0 * double(in_) + 4;  // LinearFeatureBaseline's
    rows_per_feature_ = 1e300;
    for (const std::vector<int>& g : groups)
      rows_per_feature_ = std::min(rows_per_feature_, double(g.size()) / features);
    for (const std::vector<int>& g : groups) {
      LinearFeatureBaseline baseline;
      baseline.fit(xin_, t_feature_, ret_, g);
      baseline.predict(xin_, t_feature_, g, value_);
    }
  }
  for (int n = 0; n < N; ++n)  // GAE(lambda) with the baseline
    per_trial(n, [&](auto r, auto v, auto c, auto a, auto ret) {
      discounted_gae(r, v, c, config_.gamma, config_.gae_lambda, a, ret);
    });
  if (config_.normalize_advantages) {
    rows_of(true);
    for (const std::vector<int>& g : groups) {
      double s = 0, s2 = 0;
      for (int r : g) s += adv_[size_t(r)], s2 += double(adv_[size_t(r)]) * adv_[size_t(r)];
      const double mean = s / double(g.size());
      const double sd = std::sqrt(std::max(0.0, s2 / double(g.size()) - mean * mean));
      for (int r : g) adv_[size_t(r)] = float((adv_[size_t(r)] - mean) / (sd + 1e-8));
    }
  }
}

void Rl2Agent::minibatch(std::span<const int> idx, PpoInputs<float>& out) const {
  const TrialBatch& b = *batch_;
  const int M = int(idx.size()), L = b.length;
  int Lm = 0;
  for (int n : idx) Lm = std::max(Lm, b.steps[size_t(n)]);
  out.M = M;
  out.Lm = Lm;
  out.x.setZero(Lm * M, in_);
  out.act.setZero(Lm * M, config_.act_dim);
  out.old_logp.setZero(Lm * M, 1);
  out.adv.setZero(Lm * M, 1);
  out.ret.setZero(Lm * M, 1);
  out.mask.setZero(Lm * M, 1);
  for (int m = 0; m < M; ++m)
    for (int t = 0; t < b.steps[size_t(idx[size_t(m)])]; ++t) {
      const int dst = t * M + m, src = idx[size_t(m)] * L + t;
      out.x.row(dst) = xin_.row(src);
      out.act.row(dst) = b.act.row(src);
      out.old_logp(dst, 0) = old_logp_[size_t(src)];
      out.adv(dst, 0) = adv_[size_t(src)];
      out.ret(dst, 0) = ret_[size_t(src)];
      out.mask(dst, 0) = 1;
    }
}

void Rl2Agent::evaluate_batch() {
  const TrialBatch& b = *batch_;
  std::vector<int> all(static_cast<size_t>(b.trials));
  for (int n = 0; n < b.trials; ++n) all[size_t(n)] = n;
  minibatch(all, mb_);
  tape_.clear();
  Var x = tape_.input(mb_.x);
  Var mean = rl2_sequence(tape_, net_, false, x, mb_.M, mb_.Lm, 0);
  Var lp = rl2_log_prob(tape_, mean, tape_.input(mb_.act), rl2_log_std(tape_, net_));
  Var v = net_.has_value ? rl2_sequence(tape_, net_, true, x, mb_.M, mb_.Lm, 0) : lp;
  for (int n = 0; n < b.trials; ++n)
    for (int t = 0; t < b.steps[size_t(n)]; ++t) {
      const size_t r = size_t(n) * size_t(b.length) + size_t(t);
      old_logp_[r] = tape_.value(lp)(t * mb_.M + n, 0);
      if (net_.has_value) value_[r] = tape_.value(v)(t * mb_.M + n, 0);
    }
}

TrainStats Rl2Agent::train_trials(const TrialBatch& batch, Rng& rng) {
  prepare(batch);
  const int N = batch.trials;
  const int size = config_.minibatch > 0 ? std::min(config_.minibatch, N) : N;
  std::vector<int> order(static_cast<size_t>(N));
  for (int n = 0; n < N; ++n) order[size_t(n)] = n;
  TrainStats stats;
  int steps = 0;
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    for (int k = N - 1; k > 0; --k) std::swap(order[size_t(k)], order[rng.below(uint64_t(k + 1))]);
    for (int start = 0; start < N; start += size) {
      const int M = std::min(size, N - start);
      minibatch(std::span(order).subspan(size_t(start), size_t(M)), mb_);
      tape_.clear();
      Var loss = rl2_ppo_loss(tape_, net_, config_, mb_, &stats);
      check_finite(tape_.scalar(loss), "rl2 PPO loss");
      adam_.zero_grad();
      tape_.backward(loss);
      adam_.step();
      ++steps;
    }
  }
  for (auto& [k, v] : stats) v /= std::max(1, steps);
  stats["action_std"] = std::exp(double(net_.log_std.value.mean()));
  // Below ~1 the in-sample fit interpolates the returns and the advantages are mostly noise.
  if (config_.baseline == Rl2Baseline::kLinear)
    stats["baseline_rows_per_feature"] = rows_per_feature_;
  return stats;
}

void Rl2Agent::save(BinaryWriter& out) const {
  put_params(out, const_cast<Rl2Net<float>&>(net_).params());
  put_adam(out, adam_);
}

void Rl2Agent::load(BinaryReader& in) {
  get_params(in, net_.params());
  get_adam(in, adam_);
}

}  // namespace ocean
