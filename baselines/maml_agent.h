#pragma once
// ProMP (Rothfuss et al. 2019) and E-MAML (Stadie et al. 2018), the OCEAN paper's gradient-based
// baselines, as the ProMP repository (jonasrothfuss/ProMP, master) runs them; /shared/RL2.md
// section 4 sets out its files. A Gaussian MLP policy (obs -> (64, 64) tanh -> mean, a
// state-independent log-std) acting in ProMP's normalised range [-scale, scale] (the env gets
// a / scale, clipped), adapted to each task by a policy-gradient step on its own episodes,
//   theta'_i = theta - alpha grad_theta L_in,i(theta)                      (MAML eq. 1)
// and meta-trained through that step: the outer objective of theta' is differentiated with
// respect to theta, second derivatives included (the tape's gradients(): the inner gradient is
// itself a recorded graph).
//
// One iteration on the trainer's on-policy branch: meta_batch tasks x rollouts episodes with
// theta (phase 0); per task the inner step on them (adapt_trials); the same tasks' episodes with
// their theta'_i (phase 1; each further inner step adds a phase); then the outer update
// (train_trials), whose score is the post-update return. Per task and phase the returns are fit
// by the linear feature baseline, GAE gives the advantages, and they are standardised.
// - ProMP (meta_algos/pro_mp.py): inner loss LVC, -mean(pi_theta / pi_theta_old A) (its value is
//   the likelihood-ratio objective, its meta-gradient has low variance); outer loss the mean over
//   tasks of the PPO-clipped surrogate of pi_theta' / pi_theta'_old on the post-update samples
//   (ProMP eq. 8), plus eta KL(pi_theta_old || pi_theta) on the pre-update samples; 5 Adam steps
//   per iteration, without resampling.
// - E-MAML (meta_algos/trpo_maml.py, exploration=True, inner_type log_likelihood): inner loss
//   -mean(log pi_theta A); outer loss the mean over tasks of -mean(pi_theta' / pi_theta'_old A)
//   - mean(R~) mean(log pi_theta(a_pre | s_pre)), R~ the post-update rewards standardised over the
//   meta-batch (E-MAML's exploration term); one TRPO step, KL(pi_theta'_old || pi_theta') <= delta
//   on the post-update samples, by conjugate gradient on exact Hessian-vector products of that KL
//   at theta_old (MamlKlCurvature; ProMP's code takes finite differences of its gradient) and a
//   backtracking line search.

#include <array>
#include <span>
#include <utility>
#include <vector>

#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "agents/on_policy_agent.h"

namespace ocean {

enum class MamlAlgo { kProMP, kEMaml };

struct MamlConfig {
  int obs_dim = 0, act_dim = 0;
  MamlAlgo algo = MamlAlgo::kProMP;
  int hidden = 64;             // width of the policy's hidden layers
  int depth = 2;               // hidden layers (tanh)
  double init_std = 1.0;       // initial action std, in the policy's units
  double action_scale = 10.0;  // ProMP's normalize(): the policy acts in [-scale, scale]
  int meta_batch = 40;         // tasks per iteration
  int rollouts = 20;           // episodes per task and phase
  int inner_steps = 1;         // inner gradient steps (phases = inner_steps + 1)
  double inner_lr = 0.1;       // inner step size alpha
  bool first_order = false;    // the inner gradient held constant in the meta-gradient (FO-MAML)
  double gamma = 0.99;         // discount
  double gae_lambda = 1.0;     // GAE lambda
  // ProMP
  double lr = 1e-3;          // Adam learning rate of the outer steps
  int outer_steps = 5;       // Adam steps per iteration (num_promp_steps)
  double clip = 0.3;         // PPO clip range of the outer objective
  double kl_penalty = 5e-4;  // eta, weight of the pre-update KL (init_inner_kl_penalty, fixed)
  // E-MAML
  double trust_region = 0.01;    // delta, the bound on the post-update KL (TRPO step_size)
  int cg_iters = 10;             // conjugate-gradient iterations
  double backtrack_ratio = 0.8;  // line-search step shrink
  int max_backtracks = 15;       // line-search steps
  bool exploration = true;       // E-MAML's exploration term (false: MAML-TRPO)
  // Memory: tasks per tape for the outer objective (0: all). One tape holds every task's
  // second-order graph at once (about 5 GB for ProMP at 40 tasks of 10,000 steps); with k > 0
  // the objective, its gradient and the line search take k tasks at a time and add their shares:
  // the same numbers up to float rounding, that tape in about k/meta_batch of the memory.
  // E-MAML's MamlKlCurvature keeps a tape per task and phase whatever k (7.75 GB on the cheetah).
  int task_chunk = 0;
};

/// The policy: an MLP mean (Glorot-uniform weights, zero biases: ProMP's TF dense layers) and a
/// state-independent log-std (1, act_dim) starting at log(init_std).
template <class T>
struct MamlNet {
  MamlNet(const MamlConfig& config, Rng& rng);
  nn::Mlp<T> mean;
  nn::Param<T> log_std;
  /// The mean's parameters (layer by layer, weight then bias), then the log-std.
  nn::ParamList<T> params();
};

/// One task's steps of one phase, as the losses read them (R rows, episode after episode).
template <class T>
struct MamlSamples {
  nn::Matrix<T> obs;          // (R, obs_dim)
  nn::Matrix<T> act;          // (R, act_dim) the sampled actions, in the policy's units
  nn::Matrix<T> adv;          // (R, 1) advantages (GAE), standardised within the task
  nn::Matrix<T> old_logp;     // (R, 1) their log-probability under the sampling policy
  nn::Matrix<T> old_mean;     // (R, act_dim) the sampling policy's mean
  nn::Matrix<T> old_log_std;  // (1, act_dim) the sampling policy's log-std
  double adj_reward = 0;  // mean of the task's rewards standardised over the meta-batch (E-MAML)
};

/// samples[phase][task]: phase 0 from theta, phase j from the j-times adapted parameters.
template <class T>
using MamlPhases = std::vector<std::vector<MamlSamples<T>>>;

/// The policy's mean (R, act_dim) and floored log-std (1, act_dim) for `obs`, with parameter
/// nodes `theta` (MamlNet::params() order) in place of the network's own.
template <class T>
void maml_policy(nn::Tape<T>& tape, MamlNet<T>& net, std::span<const nn::Var> theta, nn::Var obs,
                 nn::Var& mean, nn::Var& log_std);
/// KL(old || new) of diagonal Gaussians, summed over action dimensions: (R, 1).
template <class T>
nn::Var gaussian_kl(nn::Tape<T>& tape, nn::Var old_mean, nn::Var old_log_std, nn::Var mean,
                    nn::Var log_std);
/// The inner loss of one task's samples with parameters theta: ProMP's LVC -mean(exp(log pi -
/// log pi_old) A), E-MAML's -mean(log pi A).
template <class T>
nn::Var maml_inner_loss(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                        std::span<const nn::Var> theta, const MamlSamples<T>& s);
/// One inner step: out = theta - alpha grad L_in(theta), differentiable in theta (with
/// first_order, the gradient is detached).
template <class T>
void maml_adapt(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                std::span<const nn::Var> theta, const MamlSamples<T>& s, std::vector<nn::Var>& out);

/// The outer objective of one iteration on the tape, with theta the network's parameter nodes.
struct MamlObjective {
  nn::Var loss;                // what the outer step minimises
  nn::Var kl;                  // ProMP: the mean pre-update KL; E-MAML: the mean post-update KL
  nn::Var surrogate;           // the loss without the KL penalty / exploration term
  std::vector<nn::Var> theta;  // the parameter nodes (params() order)
};
/// ProMP: mean_i PPO-clip(pi_theta'_i / pi_old; A) + eta mean_j mean_i KL(pi_old || pi_theta_j,i)
/// on phase j < K; E-MAML: mean_i [-mean(pi_theta'_i / pi_old A) - adj_i mean(log
/// pi_theta(a_pre))], kl = mean_i KL(pi_old || pi_theta'_i) on the last phase. theta'_i: K inner
/// steps. With `count` tasks from `first` (of the N in a phase): their share of the objective
/// (loss, kl and surrogate summed over those tasks, divided by N; ProMP's kl, a mean over K
/// phases too, by N K), so that the shares of a
/// partition of the tasks add up to the whole objective.
template <class T>
MamlObjective maml_objective(nn::Tape<T>& tape, MamlNet<T>& net, const MamlConfig& config,
                             const MamlPhases<T>& phases, size_t first = 0,
                             size_t count = size_t(-1));

/// E-MAML's trust-region curvature: H v for the mean post-update KL(pi_theta'_old || pi_theta'
/// (theta)) at theta_old, the theta whose adapted parameters sampled the last phase. There the KL
/// and its gradient in theta' vanish, and H = J^T G J exactly (the dropped term carries dKL /
/// dtheta'): J = dtheta'/dtheta = (I - alpha H_{K-1}) ... (I - alpha H_0), H_j the Hessian of phase
/// j's inner loss at theta_j (J = I first-order), G the KL's Hessian in theta' (the post-update
/// policy's Fisher information). Each product is then a first-order backward over second-order
/// graphs recorded once per iteration (a tape per task and phase), where differentiating the
/// KL's gradient through the inner step records a third-order graph of every task.
template <class T>
class MamlKlCurvature {
 public:
  /// Records every task's graphs at the network's parameter values.
  void record(MamlNet<T>& net, const MamlConfig& config, const MamlPhases<T>& phases);
  /// H v, v in params() order.
  std::vector<nn::Matrix<T>> product(const std::vector<nn::Matrix<T>>& v);

 private:
  struct Graph {
    nn::Tape<T> tape;
    std::vector<nn::Var> leaf, grad;  // theta_j as inputs; the gradient of the phase's loss
  };
  // (I - alpha H_j) u, or G u on the last phase's graph (is_kl).
  std::vector<nn::Matrix<T>> times(Graph& g, const std::vector<nn::Matrix<T>>& u, bool is_kl);
  std::vector<std::vector<Graph>> graphs_;  // [task][phase]
  double inner_lr_ = 0;
  bool first_order_ = false;
};

class MamlAgent : public OnPolicyAgent {
 public:
  MamlAgent(MamlConfig config, Rng& init_rng);

  // ---- MetaAgent: one env (evaluation) ----
  /// A new task: the pre-update parameters, no episodes.
  void reset_belief() override;
  void infer_posterior(const nn::Mat&) override {}
  /// After each episode: once the current phase holds `rollouts` episodes, the inner step on
  /// them (at most inner_steps times per task); the next episodes act with theta'.
  void infer_posterior_from_online_context() override;
  void start_trajectory(Rng& rng) override;
  void act(const float* obs, bool deterministic, Rng& rng, float* action) override;
  void observe(const float* obs, const float* action, float reward, const float* next_obs,
               bool terminal, Rng& rng) override;
  /// A MAML agent learns from trials (train_trials); a MetaBatch is a logic error.
  TrainStats train(const MetaBatch& batch, Rng& rng) override;
  int context_dim() const override { return 0; }
  void save(BinaryWriter& out) const override;
  void load(BinaryReader& in) override;

  // ---- OnPolicyAgent: meta_batch tasks x rollouts one-episode trials, task-major ----
  int phases() const override { return config_.inner_steps + 1; }
  int tasks_per_iteration() const override { return config_.meta_batch; }
  int trials_per_task() const override { return config_.rollouts; }
  void begin_trials(int n) override;
  /// Trial i acts with its task's parameters (task i / rollouts): theta in phase 0, theta'.
  void act_trials(const float* obs, bool deterministic, Rng& rng, float* actions) override;
  void observe_trials(const float*, const uint8_t*) override {}
  /// Processes a phase (baseline, advantages, the sampling policy's log-probabilities) and takes
  /// each task's inner step for the next phase.
  void adapt_trials(const TrialBatch& batch) override;
  /// Processes the last phase and takes the outer update; the iteration's phases are dropped.
  TrainStats train_trials(const TrialBatch& batch, Rng& rng) override;

  MamlNet<float>& net() { return net_; }
  const MamlConfig& config() const { return config_; }
  /// The phases processed so far this iteration (samples[phase][task]).
  const MamlPhases<float>& phases_processed() const { return phases_; }

 private:
  // A phase's samples per task: `tasks` groups of batch.trials / tasks consecutive trials, group
  // k sampled with params[k] (advantages, and that policy's log-probabilities and outputs).
  std::vector<MamlSamples<float>> process(const TrialBatch& batch, int tasks,
                                          const std::vector<std::vector<nn::Mat>>& params);
  // One inner step per task: from params[k] on samples[k].
  std::vector<std::vector<nn::Mat>> adapt_all(const std::vector<std::vector<nn::Mat>>& params,
                                              const std::vector<MamlSamples<float>>& samples);
  TrainStats promp_step();
  TrainStats emaml_step();
  // The outer update's tasks in parts of task_chunk (one part of all with 0): {first, count}.
  std::vector<std::pair<size_t, size_t>> task_parts() const;
  // The objective over all parts with the parameters' values: {loss, surrogate, kl}.
  std::array<double, 3> objective_values(const std::vector<std::pair<size_t, size_t>>& parts);
  // Adds d loss / d theta of each part into the parameters' grad; returns the summed loss.
  double accumulate_gradient(const std::vector<std::pair<size_t, size_t>>& parts);
  // Actions (policy units) for the rows of obs with the given parameter values: samples, or the
  // means when `deterministic`.
  void sample(const nn::Mat& obs, const std::vector<nn::Mat>& params, bool deterministic, Rng& rng,
              nn::Mat& actions);

  MamlConfig config_;
  MamlNet<float> net_;
  nn::ParamList<float> params_;
  nn::Adam<float> adam_;
  nn::Tape<float> tape_;
  MamlKlCurvature<float> curvature_;  // E-MAML

  // Training: the trials now running, theta's values for phase 0, each task's adapted parameter
  // values for the later phases (empty in phase 0), and the phases processed this iteration.
  int trials_ = 0;
  std::vector<nn::Mat> theta_;
  std::vector<std::vector<nn::Mat>> task_params_;
  MamlPhases<float> phases_;

  // Evaluation: the current task's parameters, its phase, and the phase's episodes so far.
  std::vector<nn::Mat> eval_params_;
  int eval_phase_ = 0;
  std::vector<float> eval_obs_, eval_act_, eval_reward_, pending_act_;
  std::vector<int> eval_episode_start_;
  nn::Mat obs_rows_, act_rows_;
};

extern template struct MamlNet<float>;
extern template struct MamlNet<double>;

}  // namespace ocean
