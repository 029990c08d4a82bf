#include "baselines/maml_agent.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "baselines/advantage.h"
#include "baselines/rl2_agent.h"

namespace ocean {

using nn::Axis;
using nn::Var;

namespace {

constexpr double kLogStdFloor = -13.815510557964274;  // log(1e-6), ProMP's min_std

void check_finite(double v, const std::string& what) {
  if (!std::isfinite(v))
    throw std::runtime_error("non-finite " + what + " (" + std::to_string(v) + ")");
}

std::vector<int> widths(const MamlConfig& c) {
  std::vector<int> w{c.obs_dim};
  for (int k = 0; k < c.depth; ++k) w.push_back(c.hidden);
  w.push_back(c.act_dim);
  return w;
}

// Mean of (1, 1) nodes.
template <class T>
Var mean_of(nn::Tape<T>& tape, const std::vector<Var>& scalars) {
  return tape.mean(tape.concat(scalars));
}

// The inner loss from the policy's outputs on s (maml_inner_loss without the forward pass).
template <class T>
Var inner_loss(nn::Tape<T>& tape, const MamlConfig& config, Var logp, const MamlSamples<T>& s) {
  const Var adv = tape.input(s.adv);
  if (config.algo == MamlAlgo::kProMP)  // LVC: pi / pi_old, the denominator a constant
    return tape.neg(tape.mean(tape.mul(tape.exp(tape.sub(logp, tape.input(s.old_logp))), adv)));
  return tape.neg(tape.mean(tape.mul(logp, adv)));  // E-MAML: the likelihood-ratio estimator
}

// theta - alpha grad(loss) (the gradient detached for the first-order variant).
template <class T>
void inner_step(nn::Tape<T>& tape, const MamlConfig& config, std::span<const Var> theta, Var loss,
                std::vector<Var>& out) {
  const std::vector<Var> g = tape.gradients(loss, theta);
  out.resize(theta.size());
  for (size_t k = 0; k < theta.size(); ++k)
    out[k] = tape.sub(
        theta[k], tape.affine(config.first_order ? tape.detach(g[k]) : g[k], T(config.inner_lr)));
}

// Flat-vector algebra over per-parameter matrices (the conjugate gradient's).
double dot(const std::vector<nn::Mat>& a, const std::vector<nn::Mat>& b) {
  double s = 0;
  for (size_t k = 0; k < a.size(); ++k)
    s += (a[k].cast<double>().array() * b[k].cast<double>().array()).sum();
  return s;
}
void axpy(double alpha, const std::vector<nn::Mat>& x, std::vector<nn::Mat>& y) {
  for (size_t k = 0; k < x.size(); ++k) y[k] += float(alpha) * x[k];
}

std::vector<nn::Mat> values(const nn::ParamList<float>& params) {
  std::vector<nn::Mat> v;
  for (const nn::Param<float>* p : params) v.push_back(p->value);
  return v;
}

std::vector<nn::Mat> grads(const nn::ParamList<float>& params) {
  std::vector<nn::Mat> v;
  for (const nn::Param<float>* p : params) v.push_back(p->grad);
  return v;
}

}  // namespace

template <class T>
MamlNet<T>::MamlNet(const MamlConfig& c, Rng& rng)
    : mean(widths(c), nn::Activation::kTanh, rng, "maml/mean") {
  // Glorot-uniform weights and zero biases (tf.contrib.layers.xavier_initializer, zeros).
  nn::ParamList<T> ps = mean.params();
  for (size_t k = 0; k < ps.size(); ++k) {
    nn::Matrix<T>& v = ps[k]->value;
    if (k % 2 == 1) {
      v.setZero();
      continue;
    }
    const double limit = std::sqrt(6.0 / double(v.rows() + v.cols()));
    nn::fill_uniform<T>(v, T(-limit), T(limit), rng);
  }
  log_std.name = "maml/log_std";
  log_std.value.setConstant(1, c.act_dim, T(std::log(c.init_std)));
  log_std.zero_grad();
}

template <class T>
nn::ParamList<T> MamlNet<T>::params() {
  nn::ParamList<T> p = mean.params();
  p.push_back(&log_std);
  return p;
}

template <class T>
void maml_policy(nn::Tape<T>& tape, MamlNet<T>& net, std::span<const Var> theta, Var obs, Var& mean,
                 Var& log_std) {
  mean = net.mean.forward(tape, obs, theta.first(theta.size() - 1));
  log_std = tape.clamp(theta.back(), T(kLogStdFloor), T(20));
}

template <class T>
Var gaussian_kl(nn::Tape<T>& tape, Var old_mean, Var old_log_std, Var mean, Var log_std) {
  // sum_d log(s1 / s0) + (s0^2 + (m0 - m1)^2) / (2 s1^2) - 1/2
  const double A = double(tape.value(mean).cols());
  const Var two_var = tape.affine(tape.exp(tape.affine(log_std, T(2))), T(2));  // (1, A)
  const Var num = tape.add(tape.exp(tape.affine(old_log_std, T(2))),
                           tape.square(tape.sub(old_mean, mean)));  // (R, A)
  const Var quad = tape.sum(tape.div(num, two_var), Axis::kCols);   // (R, 1)
  return tape.add(quad, tape.affine(tape.sum(tape.sub(log_std, old_log_std)), T(1), T(-0.5 * A)));
}

template <class T>
Var maml_inner_loss(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                    std::span<const Var> theta, const MamlSamples<T>& s) {
  Var mean, log_std;
  maml_policy(tape, net, theta, tape.input(s.obs), mean, log_std);
  return inner_loss(tape, config, rl2_log_prob(tape, mean, tape.input(s.act), log_std), s);
}

template <class T>
void maml_adapt(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                std::span<const Var> theta, const MamlSamples<T>& s, std::vector<Var>& out) {
  inner_step(tape, config, theta, maml_inner_loss(tape, net, config, theta, s), out);
}

template <class T>
MamlObjective maml_objective(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                             const MamlPhases<T>& phases, size_t first, size_t count) {
  MamlObjective o;
  for (nn::Param<T>* p : net.params()) o.theta.push_back(tape.param(*p));
  const size_t K = phases.size() - 1, N = phases[0].size();
  const size_t end = std::min(N, first + std::min(count, N));
  if (first >= end)
    throw std::logic_error("maml: no task from " + std::to_string(first) + " of " +
                           std::to_string(N));
  const bool promp = config.algo == MamlAlgo::kProMP;
  // Mean over tasks (and phases) of (1, 1) nodes; a share of it for a part of the tasks.
  const auto average = [&](const std::vector<Var>& v, size_t per_task) {
    if (first == 0 && end == N) return mean_of(tape, v);
    return tape.affine(tape.sum(tape.concat(v)), T(1.0 / double(N * per_task)));
  };
  std::vector<std::vector<Var>> theta(N, o.theta);  // each task's parameters after j inner steps
  std::vector<Var> kls, surr, explore, next;
  // ---- inner steps: theta_{j+1,i} = theta_{j,i} - alpha grad L_in(theta_{j,i}; phase j) ----
  for (size_t j = 0; j < K; ++j)
    for (size_t i = first; i < end; ++i) {
      const MamlSamples<T>& s = phases[j][i];
      Var mean, log_std;
      maml_policy(tape, net, theta[i], tape.input(s.obs), mean, log_std);
      const Var logp = rl2_log_prob(tape, mean, tape.input(s.act), log_std);
      if (promp)  // ProMP's penalty: KL(pi_old || pi_theta_j) on the phase's own samples
        kls.push_back(tape.mean(
            gaussian_kl(tape, tape.input(s.old_mean), tape.input(s.old_log_std), mean, log_std)));
      if (!promp && config.exploration && j == 0)  // E-MAML: -mean(R~) mean(log pi_theta(a_pre))
        explore.push_back(tape.affine(tape.mean(logp), T(-phases[K][i].adj_reward)));
      inner_step(tape, config, theta[i], inner_loss(tape, config, logp, s), next);
      theta[i] = next;
    }
  // ---- the outer surrogate on the post-update samples ----
  std::vector<Var> outer_kls;
  for (size_t i = first; i < end; ++i) {
    const MamlSamples<T>& s = phases[K][i];
    Var mean, log_std;
    maml_policy(tape, net, theta[i], tape.input(s.obs), mean, log_std);
    const Var logp = rl2_log_prob(tape, mean, tape.input(s.act), log_std);
    const Var ratio = tape.exp(tape.sub(logp, tape.input(s.old_logp)));
    const Var adv = tape.input(s.adv);
    if (promp) {  // ProMP eq. 8 (PPO's clipped surrogate)
      const Var clipped = tape.mul(tape.clamp(ratio, T(1 - config.clip), T(1 + config.clip)), adv);
      surr.push_back(tape.neg(tape.mean(tape.minimum(tape.mul(ratio, adv), clipped))));
    } else {  // TRPO's surrogate, and its constraint
      surr.push_back(tape.neg(tape.mean(tape.mul(ratio, adv))));
      outer_kls.push_back(tape.mean(
          gaussian_kl(tape, tape.input(s.old_mean), tape.input(s.old_log_std), mean, log_std)));
    }
  }
  o.surrogate = average(surr, 1);
  if (promp) {
    o.kl = average(kls, K);
    o.loss = tape.add(o.surrogate, tape.affine(o.kl, T(config.kl_penalty)));
  } else {
    o.kl = average(outer_kls, 1);
    o.loss = explore.empty() ? o.surrogate : tape.add(o.surrogate, average(explore, 1));
  }
  return o;
}

template <class T>
void MamlKlCurvature<T>::record(MamlNet<T>& net, const MamlConfig& config,
                                const MamlPhases<T>& phases) {
  const size_t K = phases.size() - 1, N = phases[0].size();
  inner_lr_ = config.inner_lr;
  first_order_ = config.first_order;
  graphs_.resize(N);
  for (size_t i = 0; i < N; ++i) {
    graphs_[i].resize(K + 1);
    std::vector<nn::Matrix<T>> theta;  // theta_j's values, from theta
    for (nn::Param<T>* p : net.params()) theta.push_back(p->value);
    for (size_t j = 0; j <= K; ++j) {
      Graph& g = graphs_[i][j];
      g.tape.clear();
      g.leaf.clear();
      for (const nn::Matrix<T>& m : theta) g.leaf.push_back(g.tape.input(m, true));
      if (j < K) {  // the inner loss's gradient at theta_j, and theta_{j+1}
        g.grad =
            g.tape.gradients(maml_inner_loss(g.tape, net, config, g.leaf, phases[j][i]), g.leaf);
        for (size_t k = 0; k < theta.size(); ++k)
          theta[k] = theta[k] - T(config.inner_lr) * g.tape.value(g.grad[k]);
      } else {  // the task's share of the mean KL, and its gradient in theta'
        const MamlSamples<T>& s = phases[K][i];
        Var mean, log_std;
        maml_policy(g.tape, net, g.leaf, g.tape.input(s.obs), mean, log_std);
        const Var kl = g.tape.mean(gaussian_kl(g.tape, g.tape.input(s.old_mean),
                                               g.tape.input(s.old_log_std), mean, log_std));
        g.grad = g.tape.gradients(g.tape.affine(kl, T(1.0 / double(N))), g.leaf);
      }
    }
  }
}

template <class T>
std::vector<nn::Matrix<T>> MamlKlCurvature<T>::times(Graph& g, const std::vector<nn::Matrix<T>>& u,
                                                     bool is_kl) {
  g.tape.backward(g.grad, u);  // d (grad . u) / d leaf: the Hessian times u
  std::vector<nn::Matrix<T>> out(u.size());
  for (size_t k = 0; k < u.size(); ++k)
    out[k] = is_kl ? g.tape.grad(g.leaf[k]) : u[k] - T(inner_lr_) * g.tape.grad(g.leaf[k]);
  return out;
}

template <class T>
std::vector<nn::Matrix<T>> MamlKlCurvature<T>::product(const std::vector<nn::Matrix<T>>& v) {
  std::vector<nn::Matrix<T>> total;
  for (const nn::Matrix<T>& m : v) total.push_back(nn::Matrix<T>::Zero(m.rows(), m.cols()));
  for (std::vector<Graph>& task : graphs_) {
    const size_t K = task.size() - 1;
    std::vector<nn::Matrix<T>> u = v;  // J v
    for (size_t j = 0; j < K && !first_order_; ++j) u = times(task[j], u, false);
    u = times(task[K], u, true);                                                 // G J v
    for (size_t j = K; j-- > 0 && !first_order_;) u = times(task[j], u, false);  // J^T G J v
    for (size_t k = 0; k < u.size(); ++k) total[k] += u[k];
  }
  return total;
}

#define OCEAN_MAML_INSTANTIATE(T)                                                                 \
  template struct MamlNet<T>;                                                                     \
  template void maml_policy<T>(nn::Tape<T>&, MamlNet<T>&, std::span<const Var>, Var, Var&, Var&); \
  template Var gaussian_kl<T>(nn::Tape<T>&, Var, Var, Var, Var);                                  \
  template Var maml_inner_loss<T>(nn::Tape<T>&, MamlNet<T>&, const MamlConfig&,                   \
                                  std::span<const Var>, const MamlSamples<T>&);                   \
  template void maml_adapt<T>(nn::Tape<T>&, MamlNet<T>&, const MamlConfig&, std::span<const Var>, \
                              const MamlSamples<T>&, std::vector<Var>&);                          \
  template MamlObjective maml_objective<T>(nn::Tape<T>&, MamlNet<T>&, const MamlConfig&,          \
                                           const MamlPhases<T>&, size_t, size_t);                 \
  template class MamlKlCurvature<T>;
OCEAN_MAML_INSTANTIATE(float)
OCEAN_MAML_INSTANTIATE(double)
#undef OCEAN_MAML_INSTANTIATE

MamlAgent::MamlAgent(MamlConfig config, Rng& rng)
    : config_(config),
      net_(config_, rng),
      params_(net_.params()),
      adam_(params_, {.lr = config.lr}) {
  pending_act_.assign(size_t(config_.act_dim), 0.0f);
  reset_belief();
}

void MamlAgent::sample(const nn::Mat& obs, const std::vector<nn::Mat>& params, bool deterministic,
                       Rng& rng, nn::Mat& actions) {
  net_.mean.infer(obs, actions, std::span(params).first(params.size() - 1));
  const nn::Mat& log_std = params.back();
  if (deterministic) return;
  for (Eigen::Index r = 0; r < actions.rows(); ++r)
    for (Eigen::Index j = 0; j < actions.cols(); ++j)
      actions(r, j) +=
          float(std::exp(std::max(double(log_std(0, j)), kLogStdFloor)) * rng.normal());
}

// ---- training: phases of one-episode trials, task-major ----

void MamlAgent::begin_trials(int n) {
  trials_ = n;
  if (task_params_.empty()) theta_ = values(params_);
}

void MamlAgent::act_trials(const float* obs, bool deterministic, Rng& rng, float* actions) {
  const int n = trials_, O = config_.obs_dim, A = config_.act_dim, R = config_.rollouts;
  const int groups = task_params_.empty() ? 1 : (n + R - 1) / R;
  if (!task_params_.empty() && groups > int(task_params_.size()))
    throw std::logic_error("maml: " + std::to_string(n) + " trials for " +
                           std::to_string(task_params_.size()) + " adapted tasks of " +
                           std::to_string(R) + " rollouts");
  for (int k = 0; k < groups; ++k) {
    const int first = task_params_.empty() ? 0 : k * R;
    const int count = task_params_.empty() ? n : std::min(R, n - first);
    obs_rows_.resize(count, O);
    for (int i = 0; i < count; ++i)
      for (int j = 0; j < O; ++j) obs_rows_(i, j) = obs[(first + i) * O + j];
    sample(obs_rows_, task_params_.empty() ? theta_ : task_params_[size_t(k)], deterministic, rng,
           act_rows_);
    for (int i = 0; i < count; ++i)  // the env gets a / scale (it clips to [-1, 1])
      for (int j = 0; j < A; ++j)
        actions[(first + i) * A + j] = act_rows_(i, j) / float(config_.action_scale);
  }
}

std::vector<MamlSamples<float>> MamlAgent::process(
    const TrialBatch& b, int tasks, const std::vector<std::vector<nn::Mat>>& params) {
  const int N = b.trials, L = b.length, O = config_.obs_dim, A = config_.act_dim;
  if (tasks < 1 || N % tasks != 0 || int(params.size()) != tasks)
    throw std::logic_error("maml: " + std::to_string(N) + " trials do not split into " +
                           std::to_string(tasks) + " tasks");
  const int per = N / tasks;
  // E-MAML's R~: every step's reward standardised over the phase (the meta-batch).
  double sum = 0, sum2 = 0, count = 0;
  for (int n = 0; n < N; ++n)
    for (int t = 0; t < b.steps[size_t(n)]; ++t) {
      const double r = b.reward[size_t(n * L + t)];
      sum += r, sum2 += r * r, count += 1;
    }
  const double rmean = sum / std::max(1.0, count);
  const double rstd = std::sqrt(std::max(0.0, sum2 / std::max(1.0, count) - rmean * rmean));

  std::vector<MamlSamples<float>> out(static_cast<size_t>(tasks));
  for (int k = 0; k < tasks; ++k) {
    MamlSamples<float>& s = out[size_t(k)];
    int R = 0;
    for (int n = k * per; n < (k + 1) * per; ++n) R += b.steps[size_t(n)];
    s.obs.resize(R, O);
    s.act.resize(R, A);
    const size_t rows_count = static_cast<size_t>(R);
    std::vector<float> reward(rows_count), value(rows_count, 0.0f), adv(rows_count),
        ret(rows_count);
    std::vector<uint8_t> cut(rows_count);
    std::vector<int> step(rows_count), rows(rows_count);
    int r = 0;
    double adj = 0;
    for (int n = k * per; n < (k + 1) * per; ++n)
      for (int t = 0; t < b.steps[size_t(n)]; ++t, ++r) {
        const int src = n * L + t;
        s.obs.row(r) = b.obs.row(src);
        s.act.row(r) = b.act.row(src) * float(config_.action_scale);  // the policy's units
        reward[size_t(r)] = b.reward[size_t(src)];
        cut[size_t(r)] = b.episode_end[size_t(src)] || t + 1 == b.steps[size_t(n)];
        step[size_t(r)] = b.episode_step[size_t(src)];
        rows[size_t(r)] = r;
        adj += (reward[size_t(r)] - rmean) / (rstd + 1e-8);
      }
    s.adj_reward = adj / std::max(1, R);
    // The task's linear baseline, fit on its returns and predicted in-sample (ProMP), then GAE.
    discounted_gae(reward, value, cut, config_.gamma, config_.gae_lambda, adv, ret);
    LinearFeatureBaseline baseline;
    baseline.fit(s.obs, step, ret, rows);
    baseline.predict(s.obs, step, rows, value);
    discounted_gae(reward, value, cut, config_.gamma, config_.gae_lambda, adv, ret);
    double m = 0, m2 = 0;
    for (float a : adv) m += a, m2 += double(a) * a;
    m /= std::max(1, R);
    const double sd = std::sqrt(std::max(0.0, m2 / std::max(1, R) - m * m));
    s.adv.resize(R, 1);
    for (int i = 0; i < R; ++i) s.adv(i, 0) = float((adv[size_t(i)] - m) / (sd + 1e-8));
    // The sampling policy's outputs on its samples (the ratios' denominators, the KLs' old side).
    tape_.clear();
    std::vector<Var> theta;
    for (const nn::Mat& p : params[size_t(k)]) theta.push_back(tape_.input(p));
    Var mean, log_std;
    maml_policy(tape_, net_, theta, tape_.input(s.obs), mean, log_std);
    s.old_logp = tape_.value(rl2_log_prob(tape_, mean, tape_.input(s.act), log_std));
    s.old_mean = tape_.value(mean);
    s.old_log_std = tape_.value(log_std);
  }
  return out;
}

std::vector<std::vector<nn::Mat>> MamlAgent::adapt_all(
    const std::vector<std::vector<nn::Mat>>& params, const std::vector<MamlSamples<float>>& s) {
  std::vector<std::vector<nn::Mat>> out(params.size());
  std::vector<Var> theta, adapted;
  for (size_t k = 0; k < params.size(); ++k) {
    tape_.clear();
    theta.clear();
    for (const nn::Mat& p : params[k]) theta.push_back(tape_.input(p, true));
    maml_adapt(tape_, net_, config_, theta, s[k], adapted);
    for (Var v : adapted) {
      out[k].push_back(tape_.value(v));
      check_finite(double(out[k].back().sum()), "maml inner step (task " + std::to_string(k) + ")");
    }
  }
  return out;
}

void MamlAgent::adapt_trials(const TrialBatch& batch) {
  const int tasks = batch.trials / std::max(1, config_.rollouts);
  const std::vector<std::vector<nn::Mat>> params =
      task_params_.empty() ? std::vector<std::vector<nn::Mat>>(size_t(tasks), values(params_))
                           : task_params_;
  phases_.push_back(process(batch, tasks, params));
  task_params_ = adapt_all(params, phases_.back());
}

TrainStats MamlAgent::train_trials(const TrialBatch& batch, Rng&) {
  const int tasks = batch.trials / std::max(1, config_.rollouts);
  if (int(phases_.size()) + 1 != phases() || int(task_params_.size()) != tasks)
    throw std::logic_error("maml: train_trials after " + std::to_string(phases_.size()) +
                           " adapted phases of " + std::to_string(task_params_.size()) +
                           " tasks (expected " + std::to_string(phases() - 1) + " of " +
                           std::to_string(tasks) + ")");
  phases_.push_back(process(batch, tasks, task_params_));
  TrainStats stats;
  try {
    stats = config_.algo == MamlAlgo::kProMP ? promp_step() : emaml_step();
  } catch (...) {
    phases_.clear();
    task_params_.clear();
    throw;
  }
  phases_.clear();
  task_params_.clear();
  stats["action_std"] = std::exp(double(net_.log_std.value.mean()));
  return stats;
}

std::vector<std::pair<size_t, size_t>> MamlAgent::task_parts() const {
  const size_t N = phases_.front().size();
  const size_t k = config_.task_chunk > 0 ? size_t(config_.task_chunk) : N;
  std::vector<std::pair<size_t, size_t>> parts;
  for (size_t first = 0; first < N; first += k) parts.push_back({first, std::min(k, N - first)});
  return parts;
}

std::array<double, 3> MamlAgent::objective_values(
    const std::vector<std::pair<size_t, size_t>>& parts) {
  std::array<double, 3> v{0, 0, 0};
  for (const auto& [first, count] : parts) {
    tape_.clear();
    const MamlObjective o = maml_objective(tape_, net_, config_, phases_, first, count);
    v[0] += tape_.scalar(o.loss), v[1] += tape_.scalar(o.surrogate), v[2] += tape_.scalar(o.kl);
  }
  return v;
}

double MamlAgent::accumulate_gradient(const std::vector<std::pair<size_t, size_t>>& parts) {
  double loss = 0;
  for (const auto& [first, count] : parts) {
    tape_.clear();
    const MamlObjective o = maml_objective(tape_, net_, config_, phases_, first, count);
    loss += tape_.scalar(o.loss);
    tape_.backward(o.loss);
  }
  return loss;
}

TrainStats MamlAgent::promp_step() {
  TrainStats stats;
  const std::vector<std::pair<size_t, size_t>> parts = task_parts();
  for (int step = 0; step < config_.outer_steps; ++step) {
    adam_.zero_grad();
    const double loss = accumulate_gradient(parts);
    check_finite(loss, "ProMP outer loss (Adam step " + std::to_string(step) + ")");
    if (step == 0) stats["loss_before"] = loss;
    adam_.step();
  }
  const std::array<double, 3> after = objective_values(parts);  // ProMP's compute_stats
  stats["loss_after"] = after[0];
  stats["surrogate_after"] = after[1];
  stats["kl_inner"] = after[2];
  return stats;
}

TrainStats MamlAgent::emaml_step() {
  TrainStats stats;
  const std::vector<std::pair<size_t, size_t>> parts = task_parts();
  for (nn::Param<float>* p : params_) p->zero_grad();
  const double loss_before = accumulate_gradient(parts);
  check_finite(loss_before, "E-MAML outer loss");
  const std::vector<nn::Mat> g = grads(params_);
  // H v of the post-update KL at theta_old (exact there; ProMP's code takes finite differences of
  // its gradient).
  curvature_.record(net_, config_, phases_);
  auto hvp = [&](const std::vector<nn::Mat>& v) { return curvature_.product(v); };
  // Conjugate gradient for H x = g (ProMP's conjugate_gradients, residual_tol 1e-10).
  std::vector<nn::Mat> x, r = g, d = g;
  for (const nn::Mat& m : g) x.push_back(nn::Mat::Zero(m.rows(), m.cols()));
  double rr = dot(r, r);
  for (int it = 0; it < config_.cg_iters && rr >= 1e-10; ++it) {
    const std::vector<nn::Mat> z = hvp(d);
    const double dz = dot(d, z);
    if (!(dz > 0)) break;  // no curvature along d (ProMP would divide by it)
    const double a = rr / dz;
    axpy(a, d, x);
    axpy(-a, z, r);
    const double rr_new = dot(r, r);
    for (size_t k = 0; k < d.size(); ++k) d[k] = r[k] + float(rr_new / rr) * d[k];
    rr = rr_new;
  }
  const double xhx = dot(x, hvp(x));
  const double step = std::sqrt(2.0 * config_.trust_region / (xhx + 1e-8));
  stats["loss_before"] = loss_before;
  stats["loss_after"] = loss_before;
  stats["kl_outer"] = 0;
  stats["step_accepted"] = 0;
  stats["backtracks"] = config_.max_backtracks;
  if (!std::isfinite(step)) return stats;  // ProMP: "Initial step size is NaN! Rejecting the step!"
  // Backtracking line search: the first shrink that lowers the loss within the trust region.
  const std::vector<nn::Mat> before = values(params_);
  for (int n = 0; n < config_.max_backtracks; ++n) {
    const double size = step * std::pow(config_.backtrack_ratio, n);
    for (size_t k = 0; k < params_.size(); ++k) params_[k]->value = before[k] - float(size) * x[k];
    const std::array<double, 3> trial = objective_values(parts);
    const double loss = trial[0], kl = trial[2];
    if (loss < loss_before && kl <= config_.trust_region) {
      stats["loss_after"] = loss;
      stats["kl_outer"] = kl;
      stats["step_accepted"] = 1;
      stats["backtracks"] = n;
      return stats;
    }
  }
  for (size_t k = 0; k < params_.size(); ++k) params_[k]->value = before[k];  // rejected
  return stats;
}

TrainStats MamlAgent::train(const MetaBatch&, Rng&) {
  throw std::logic_error(
      "promp and emaml train on-policy on trials (train_trials), not on a "
      "MetaBatch");
}

// ---- evaluation: one env, the phases of one task in turn ----

void MamlAgent::reset_belief() {
  eval_params_ = values(params_);
  eval_phase_ = 0;
  eval_obs_.clear();
  eval_act_.clear();
  eval_reward_.clear();
  eval_episode_start_.clear();
}

void MamlAgent::start_trajectory(Rng&) {
  eval_episode_start_.push_back(int(eval_reward_.size()));
}

void MamlAgent::act(const float* obs, bool deterministic, Rng& rng, float* action) {
  const int O = config_.obs_dim, A = config_.act_dim;
  obs_rows_.resize(1, O);
  for (int j = 0; j < O; ++j) obs_rows_(0, j) = obs[j];
  sample(obs_rows_, eval_params_, deterministic, rng, act_rows_);
  for (int j = 0; j < A; ++j) {
    const float a = act_rows_(0, j) / float(config_.action_scale);
    pending_act_[size_t(j)] = a;
    action[j] = std::clamp(a, -1.0f, 1.0f);
  }
}

void MamlAgent::observe(const float* obs, const float*, float reward, const float*, bool, Rng&) {
  eval_obs_.insert(eval_obs_.end(), obs, obs + config_.obs_dim);
  eval_act_.insert(eval_act_.end(), pending_act_.begin(), pending_act_.end());
  eval_reward_.push_back(reward);
}

void MamlAgent::infer_posterior_from_online_context() {
  const int episodes = int(eval_episode_start_.size());
  if (eval_phase_ >= config_.inner_steps || episodes < config_.rollouts) return;
  const int O = config_.obs_dim, A = config_.act_dim, total = int(eval_reward_.size());
  int L = 0;
  for (int e = 0; e < episodes; ++e) {
    const int end = e + 1 < episodes ? eval_episode_start_[size_t(e + 1)] : total;
    L = std::max(L, end - eval_episode_start_[size_t(e)]);
  }
  TrialBatch b;  // the phase's episodes as one-episode trials of one task
  b.resize(episodes, L, O, A);
  for (int e = 0; e < episodes; ++e) {
    const int start = eval_episode_start_[size_t(e)];
    const int end = e + 1 < episodes ? eval_episode_start_[size_t(e + 1)] : total;
    b.steps[size_t(e)] = end - start;
    for (int t = 0; t < end - start; ++t) {
      const int row = e * L + t;
      for (int j = 0; j < O; ++j) b.obs(row, j) = eval_obs_[size_t((start + t) * O + j)];
      for (int j = 0; j < A; ++j) b.act(row, j) = eval_act_[size_t((start + t) * A + j)];
      b.reward[size_t(row)] = eval_reward_[size_t(start + t)];
      b.episode_step[size_t(row)] = t;
      b.episode_end[size_t(row)] = t + 1 == end - start;
    }
  }
  const std::vector<std::vector<nn::Mat>> params{eval_params_};
  eval_params_ = adapt_all(params, process(b, 1, params))[0];
  ++eval_phase_;
  eval_obs_.clear();
  eval_act_.clear();
  eval_reward_.clear();
  eval_episode_start_.clear();
}

void MamlAgent::save(BinaryWriter& out) const {
  put_params(out, params_);
  put_adam(out, adam_);
}

void MamlAgent::load(BinaryReader& in) {
  get_params(in, params_);
  get_adam(in, adam_);
  reset_belief();
}

}  // namespace ocean
