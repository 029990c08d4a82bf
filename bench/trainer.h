#pragma once
// The meta-training loop (PEARL Alg. 1 / OCEAN Alg. 1), trajectory collection (Alg. 2) and
// PEARL's evaluation protocol, for any MetaAgent; an OnPolicyAgent (RL2) instead collects
// trials side by side and takes one update per iteration (bench/on_policy.cpp), sharing the
// rest (task sets, evaluation, metrics, checkpoints, resume). A run lives in one folder:
// config.json, tasks.json, metrics.csv / metrics.jsonl (deterministic for a seed), timing.csv (wall
// clock), checkpoint.bin (written atomically every checkpoint_every iterations and at the end).

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agents/meta_agent.h"
#include "agents/on_policy_agent.h"
#include "agents/replay_buffer.h"
#include "bench/config.h"
#include "bench/metrics.h"
#include "tasks/batch_env.h"
#include "tasks/family.h"

namespace ocean::bench {

/// Returns of an evaluation: per task, the return of each successive trajectory.
struct Evaluation {
  std::vector<std::vector<double>> returns;  // (tasks, trajectories)
  int scored = 1;  // trajectories per task the score averages: the last (PEARL, RL2), or the
                   // post-update phase's maml_rollouts (ProMP, E-MAML)
  /// The score: the mean over tasks of the mean return of their last `scored` trajectories
  /// (PEARL's: the last trajectory's return).
  double final_return() const;
  /// Mean return of trajectory k over the tasks that have one.
  std::vector<double> by_trajectory() const;
  /// Mean return of trajectories [k * size, (k + 1) * size) over tasks and trajectories: a MAML
  /// agent's phases.
  std::vector<double> by_block(int size) const;
  /// Each (task, run)'s global belief at its end, as MetaAgent::belief_moments gives it: empty
  /// for an agent without one.
  std::vector<std::vector<double>> belief_means, belief_vars;
  /// ocean::belief_spread of those beliefs (NaN for fewer than 2 or none).
  double belief_spread() const;
};

/// Checks all of a run's config that its Trainer would, without writing anything: the values
/// (validate), the task family's parameters, max_path_length and replay_buffer_size against
/// its episodes, and the latent specs. std::invalid_argument naming the key.
void check_run_config(const Config& config);
/// How a run that stopped on an error leaves `run_dir`: "its last checkpoint is intact", or
/// that it stopped before its first checkpoint.
std::string stopped_note(const std::string& run_dir);

class Trainer {
 public:
  /// A new run in config.run_dir (created; config.json and tasks.json written into it).
  explicit Trainer(Config config);
  ~Trainer();
  /// The run in `run_dir`, continued from its checkpoint: the rest of the run gives the same
  /// metrics as an uninterrupted one (same seed and thread count). A run killed before its
  /// first checkpoint starts over. The logs are rewritten from the checkpoint's history.
  static std::unique_ptr<Trainer> resume(const std::string& run_dir);
  /// Loads `checkpoint` (a checkpoint.bin, or a run folder) for evaluation; writes nothing.
  /// A corrupt, truncated or foreign checkpoint, or a missing or edited tasks.json, is a
  /// std::runtime_error naming the file and what is wrong.
  static std::unique_ptr<Trainer> open(const std::string& checkpoint);
  /// Replaces the state by a checkpoint's bytes (checkpoint.h; `source` names them in errors).
  /// On an error the trainer is left half-loaded: discard it.
  void load_checkpoint_bytes(std::string_view bytes, const std::string& source);

  /// Trains until `config().num_iterations` (or `stop_after` more iterations when >= 0),
  /// printing a progress line per iteration to `progress`. Throws std::runtime_error naming the
  /// iteration and the loss when a loss is not finite; the last checkpoint stays as it was.
  void run(std::ostream& progress, int stop_after = -1);
  /// PEARL's evaluation on `tasks` (trajectories until num_steps_per_eval, online posterior;
  /// RL2: one trial of episodes_per_trial episodes per run, the hidden state carried across
  /// them, as it trains; ProMP, E-MAML: maml_rollouts episodes per phase, the agent's inner step
  /// after each phase but the last, scored on the last). Its actions and env resets come from
  /// `seed` alone, so evaluating never disturbs training and an evaluation is reproduced by
  /// any call with the same seed (`ocean eval` reproduces the last logged test return).
  /// Actions: the mean when `deterministic`, else sampled; by default the agent's scoring mode
  /// (the mean for off-policy agents, PEARL's protocol; sampled for RL2, as ProMP and garage
  /// score it). With `trajectories`, every step is also written there as a CSV row (header
  /// first): task, run, trajectory, step, the stage rewarded, obs, action, reward.
  Evaluation evaluate(const std::vector<tasks::Task>& tasks, uint64_t seed,
                      std::ostream* trajectories = nullptr,
                      std::optional<bool> deterministic = std::nullopt);

  const Config& config() const { return config_; }
  const tasks::TaskSet& task_set() const { return task_set_; }
  int iteration() const { return iteration_; }
  /// The agent, e.g. for the Python bindings to act with a loaded checkpoint's agent.
  MetaAgent& agent() { return *agent_; }
  /// The seed of the test evaluation at the current iteration (the metrics log's and `ocean
  /// eval`'s).
  uint64_t eval_seed() const { return uint64_t(config_.seed) * 7919 + uint64_t(iteration_); }
  /// The seed of the k-th env reset (k = 0, 1, ...) of evaluate(..., seed, ...): a stream of
  /// its own for each seed, away from the training resets' (next_env_seed()).
  static uint64_t eval_env_seed(uint64_t seed, uint64_t k) {
    return ((seed << 20) ^ 0x243f6a8885a308d3ULL) + k;
  }
  /// The seed of the next env reset of a training rollout; counts it (the counter is
  /// checkpointed).
  uint64_t next_env_seed() { return config_.seed * 1000003ULL + env_seeds_++; }
  const MetricsLog& metrics() const { return *log_; }

 private:
  struct Rollout {
    double ret = 0;
    int steps = 0;
  };
  Trainer(Config config, bool fresh);
  // Where evaluate() writes the steps of one trajectory (null: nowhere).
  struct StepLog {
    std::ostream* out = nullptr;
    size_t task = 0;
    int run = 0, trajectory = 0;
  };
  // The family's env for `task`; the oracle's observes the active goal.
  std::unique_ptr<tasks::Env> make_env(const tasks::Task& task) const;
  // One trajectory from an env reset seeded by `env_seed`.
  Rollout rollout(tasks::Env& env, uint64_t env_seed, bool deterministic, Rng& rng,
                  ReplayBuffer* rl, ReplayBuffer* enc, const StepLog* log = nullptr);
  void collect(int task, int steps, bool update_posterior, bool add_to_enc);
  void train_step(Row& sums);
  // One iteration's collection and training: metrics (losses) and timing (sample_seconds,
  // train_seconds, updates_per_second).
  void off_policy_iteration(Row& metrics, Row& timing);
  // ---- on-policy agents (RL2), in bench/on_policy.cpp ----
  void init_on_policy();
  void on_policy_iteration(Row& metrics, Row& timing);
  // Runs the iteration's trials on the batch env, trial i on train task task_of_trial[i];
  // returns the mean episode return.
  double collect_trials(const std::vector<int>& task_of_trial);
  // Whether the agent is a MAML-style on-policy agent (phases of trials on the same tasks).
  bool maml_style() const { return on_policy_ && on_policy_->tasks_per_iteration() > 0; }
  // RL2's mean-action test returns: test_return_mean_action and its _traj{k} columns.
  void evaluate_mean_action(Row& metrics, uint64_t seed);
  // The next train task to collect on: with replacement, or OCEAN's shuffled passes.
  int draw_task();
  // checkpoint.cpp: the payload of checkpoint.bin.
  void save_checkpoint() const;
  void load_checkpoint(const std::string& path);
  // The run folder's config.json, tasks.json and (when `checkpoint` exists) checkpoint.bin.
  static std::unique_ptr<Trainer> load_run(const std::string& dir, const std::string& checkpoint);

  Config config_;
  std::unique_ptr<tasks::Family> family_;
  tasks::TaskSet task_set_;
  std::vector<std::unique_ptr<tasks::Env>> train_envs_;
  std::vector<ReplayBuffer> rl_, enc_;
  std::unique_ptr<MetaAgent> agent_;
  std::unique_ptr<MetricsLog> log_;
  int max_path_ = 0;
  int iteration_ = 0;
  long env_steps_ = 0, train_steps_ = 0;
  uint64_t env_seeds_ = 0;
  Rng rng_tasks_, rng_act_, rng_batch_, rng_train_;
  MetaBatch batch_;
  std::vector<int> task_order_;  // sampling without replacement: a shuffled pass over tasks
  std::vector<float> obs_, next_obs_, act_;
  OnPolicyAgent* on_policy_ = nullptr;           // agent_, when it learns on-policy
  std::unique_ptr<tasks::BatchEnv> trial_envs_;  // one env per trial of an iteration
  TrialBatch trials_;
  int trial_episodes_ = 1;        // episodes per trial: episodes_per_trial (RL2), 1 (MAML)
  std::vector<float> trial_act_;  // (trials, act_dim)
};

}  // namespace ocean::bench
