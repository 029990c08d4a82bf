#pragma once
// RL2 (Duan et al. 2016): a recurrent Gaussian policy whose input is (obs, previous action,
// previous reward, previous done), its hidden state reset only at the start of a trial and
// carried across the trial's episode boundaries, trained on-policy by PPO (Schulman et al.
// 2017, eq. 7) over whole trials. /shared/RL2.md sets out what ProMP's `full_code` branch and
// garage do; the presets rl2.json (garage) and rl2-promp.json (ProMP) choose between them.
//
// Input at step t of a trial: [obs_t, a_{t-1}, r_{t-1}, d_{t-1}], zeros for t = 0; d = 1 on the
// last step of an episode, so the first step of the next episode sees the previous one's last
// action and reward with d = 1 (the paper's input; both references instead give that step the
// reset observation's zeros). a is the action as sampled, before the env clips it.

#include <vector>

#include "agents/nn/layers.h"
#include "agents/nn/optim.h"
#include "agents/on_policy_agent.h"
#include "baselines/advantage.h"

namespace ocean {

enum class Rl2Cell { kGru, kLstm };
/// Where returns and advantages stop: at the trial's end (RL2 paper, garage) or at each
/// episode's end (ProMP full_code).
enum class Rl2Credit { kTrial, kEpisode };
/// The value baseline: the linear feature baseline, or a learned recurrent value function.
enum class Rl2Baseline { kLinear, kRecurrent };

struct Rl2Config {
  int obs_dim = 0, act_dim = 0;
  Rl2Cell cell = Rl2Cell::kGru;
  int hidden = 64;           // width of the recurrent cell
  bool reward_input = true;  // false: the previous-reward input is always 0 (an ablation)
  double init_std = 1.0;     // initial action std (state-independent, learned)
  double lr = 1e-3;          // Adam learning rate
  double gamma = 0.99;       // discount
  double gae_lambda = 0.95;  // GAE lambda
  double clip = 0.2;         // PPO clip range epsilon
  double entropy = 0.0;      // weight of the policy's entropy, subtracted from the loss
  int epochs = 10;           // passes over the iteration's trials
  int minibatch = 32;        // trials per Adam step (0: all trials, one step per epoch)
  int bptt = 0;              // truncated backpropagation every this many steps (0: full)
  Rl2Credit credit = Rl2Credit::kTrial;
  Rl2Baseline baseline = Rl2Baseline::kLinear;
  bool fit_per_task = false;          // linear baseline: one fit per task (ProMP), else per batch
  bool normalize_advantages = false;  // standardise advantages per task (ProMP)
  // An episode's first step inside a trial: zeros (true; ProMP's and garage's RL2Env.reset:
  // [obs, 0, 0, 0]) or the previous episode's last action and reward with done 1 (false).
  bool zero_boundary_input = true;
};

/// The networks: the policy's cell and linear mean head, a state-independent log-std, and (for
/// the recurrent baseline) a value cell and head of the same width.
template <class T>
struct Rl2Net {
  Rl2Net(const Rl2Config& config, Rng& rng);
  nn::GruCell<T> gru, value_gru;
  nn::LstmCell<T> lstm, value_lstm;
  nn::Linear<T> head, value_head;  // (hidden, act_dim), (hidden, 1)
  nn::Param<T> log_std;            // (1, act_dim)
  Rl2Cell cell;
  bool has_value;
  nn::ParamList<T> params();
};

/// One minibatch of M trials, time-major: row t * M + m is step t of trial m, Lm steps.
template <class T>
struct PpoInputs {
  int M = 0, Lm = 0;
  nn::Matrix<T> x;         // (Lm * M, in) policy inputs
  nn::Matrix<T> act;       // (Lm * M, act_dim) actions taken
  nn::Matrix<T> old_logp;  // (Lm * M, 1) their log-probability under the sampling policy
  nn::Matrix<T> adv;       // (Lm * M, 1) advantages
  nn::Matrix<T> ret;       // (Lm * M, 1) returns (the recurrent value function's target)
  nn::Matrix<T> mask;      // (Lm * M, 1) 1 on real steps, 0 on padding
};

/// Runs a cell over the M sequences of x, the hidden state starting at zero (the trial's start)
/// and cut from the graph every `bptt` steps (0: never); returns the head's outputs, time-major.
template <class T>
nn::Var rl2_sequence(nn::Tape<T>& tape, Rl2Net<T>& net, bool value, nn::Var x, int M, int Lm,
                     int bptt);
/// The log-std on the tape, floored at log(1e-6) (ProMP): (1, act_dim).
template <class T>
nn::Var rl2_log_std(nn::Tape<T>& tape, Rl2Net<T>& net);
/// log N(act; mean, exp(log_std)) summed over action dimensions: (R, 1).
template <class T>
nn::Var rl2_log_prob(nn::Tape<T>& tape, nn::Var mean, nn::Var act, nn::Var log_std);
/// The PPO loss of a minibatch (PPO eq. 7, the clipped surrogate, as a masked mean over real
/// steps) minus config.entropy times the policy's entropy, plus (recurrent baseline) the
/// masked mean squared error of the value function. Diagnostics go to `stats` when given.
template <class T>
nn::Var rl2_ppo_loss(nn::Tape<T>& tape, Rl2Net<T>& net, const Rl2Config& config,
                     const PpoInputs<T>& in, TrainStats* stats = nullptr);

class Rl2Agent : public OnPolicyAgent {
 public:
  Rl2Agent(Rl2Config config, Rng& init_rng);

  // ---- MetaAgent: one env (evaluation) ----
  /// A new trial: hidden state and previous inputs to zero.
  void reset_belief() override { begin_trials(1); }
  void infer_posterior(const nn::Mat&) override {}  // RL2's memory is its hidden state
  void infer_posterior_from_online_context() override {}
  /// A new episode of the trial: the hidden state is kept; the previous-step inputs become
  /// zeros (zero_boundary_input) or carry the done flag 1.
  void start_trajectory(Rng& rng) override;
  void act(const float* obs, bool deterministic, Rng& rng, float* action) override;
  void observe(const float* obs, const float* action, float reward, const float* next_obs,
               bool terminal, Rng& rng) override;
  /// RL2 learns from trials (train_trials); a MetaBatch is a logic error.
  TrainStats train(const MetaBatch& batch, Rng& rng) override;
  int context_dim() const override { return 0; }
  void save(BinaryWriter& out) const override;
  void load(BinaryReader& in) override;

  // ---- OnPolicyAgent: n trials side by side (collection) ----
  void begin_trials(int n) override;
  void act_trials(const float* obs, bool deterministic, Rng& rng, float* actions) override;
  void observe_trials(const float* rewards, const uint8_t* episode_end) override;
  TrainStats train_trials(const TrialBatch& batch, Rng& rng) override;

  /// The first part of train_trials: policy inputs, old log-probabilities, returns and
  /// advantages of `batch`, kept for minibatch().
  void prepare(const TrialBatch& batch);
  /// The prepared data of trials idx as a minibatch.
  void minibatch(std::span<const int> idx, PpoInputs<float>& out) const;
  /// (N * L) advantages and returns of the prepared batch, trial-major like the batch.
  const std::vector<float>& advantages() const { return adv_; }
  const std::vector<float>& returns() const { return ret_; }
  /// (N * L, in) the prepared policy inputs.
  const nn::Mat& inputs() const { return xin_; }
  /// (n, hidden) the hidden state of the trials now running.
  const nn::Mat& hidden_state() const { return h_; }
  Rl2Net<float>& net() { return net_; }
  const Rl2Config& config() const { return config_; }

 private:
  // Old log-probabilities (and recurrent values) of the prepared batch's trials, no gradient.
  void evaluate_batch();

  Rl2Config config_;
  int in_;  // obs + act + 2
  Rl2Net<float> net_;
  nn::Adam<float> adam_;
  nn::Tape<float> tape_;

  // Rollout state of the trials now running (n rows).
  nn::Mat h_, c_, x_, last_act_, mean_;
  bool trial_started_ = false;  // one-env interface: whether the trial has taken a step

  // The prepared batch (prepare()).
  const TrialBatch* batch_ = nullptr;
  nn::Mat xin_;                                      // (N * L, in) policy inputs
  std::vector<float> old_logp_, value_, adv_, ret_;  // (N * L)
  std::vector<int> t_feature_;                       // (N * L) the baseline's step index
  double rows_per_feature_ = 0;                      // the smallest baseline fit's rows per feature
  PpoInputs<float> mb_;
};

extern template struct Rl2Net<float>;
extern template struct Rl2Net<double>;

}  // namespace ocean
