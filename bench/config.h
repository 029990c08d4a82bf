#pragma once
// Experiment configuration: one plain struct with a default and a one-line help per field
// (REFERENCE.md section 7: PEARL's defaults, OCEAN's where they differ). Loads from and saves to
// JSON; `key=value` overrides from the command line; an unknown key or a value of the wrong type
// is an error (std::invalid_argument) naming the key.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ocean::bench {

struct Config {
  std::string comment;  // free text: where the values come from (ignored by training)

  // ---- task ----
  std::string task = "point-robot-dirichlet";  // registered task family (see `ocean tasks`)
  nlohmann::json task_params = nlohmann::json::object();  // the family's parameters
  int seed = 0;                                           // seeds task sets, networks, sampling

  // ---- agent ----
  std::string agent = "pearl";  // pearl | stochastic-pearl | ocean | ocean-rnn | ocean-no-global |
                                // rl2 | promp | emaml | sac | sac-oracle | zero-action
  std::string critic = "v";     // v (PEARL's SAC v1) | twin_q (SAC v2, learned alpha)
  nlohmann::json latent = nlohmann::json::parse(R"([{"family":"gaussian","groups":1,"dim":5}])");
  std::string product = "plain";         // product of experts: plain (PEARL) | weighted (OCEAN)
  int net_size = 300;                    // width of policy and critic hidden layers
  int net_depth = 3;                     // hidden layers of policy and critics
  int encoder_size = 200;                // width of the context encoder's hidden layers
  int encoder_depth = 3;                 // hidden layers of the context encoder
  bool use_next_obs_in_context = false;  // context rows [s, a, r, s'] instead of [s, a, r]
  // Global KL on each context's own factor, summed, not on their product (OCEAN's --unitkl).
  bool unit_kl = false;
  // stochastic-pearl: z redrawn every step (paper) | temporal_resolution (OCEAN's code).
  std::string stochastic_pearl_resample = "step";
  nlohmann::json local_latent =
      nlohmann::json::parse(R"([{"family":"categorical","groups":2,"dim":3}])");  // OCEAN
  int local_hidden = 300;          // OCEAN: hidden width H of the local encoder
  int temporal_resolution = 10;    // OCEAN: steps per local latent refresh (tr)
  std::string tr_input = "every";  // OCEAN: every (each tr-th transition) | block (tr side by side)

  // ---- SAC ----
  double lr = 3e-4;               // Adam learning rate of every network
  double gamma = 0.99;            // discount
  double tau = 0.005;             // Polyak rate of the target networks
  double reward_scale = 5.0;      // multiplies rewards in the critic target (v critic)
  double kl_lambda = 0.1;         // weight of the KL of the latent posterior
  double policy_mean_reg = 1e-3;  // weight of mean(mu^2) in the policy loss (v critic)
  double policy_std_reg = 1e-3;   // weight of mean(log sigma^2) in the policy loss (v critic)
  double max_grad_norm = 0.0;     // clip each network's gradient norm (0: off)

  // ---- RL2 (on-policy; lr and gamma above are shared) ----
  int episodes_per_trial = 2;              // RL2: episodes per trial (hidden state reset per trial)
  std::string rl2_cell = "gru";            // RL2: gru | lstm
  int rl2_hidden = 64;                     // RL2: width of the recurrent cell
  int rl2_trials = 10;                     // RL2: trials collected per iteration
  int rl2_epochs = 10;                     // RL2: PPO epochs per iteration
  int rl2_minibatch = 32;                  // RL2: trials per Adam step (0: all, one per epoch)
  int rl2_bptt = 0;                        // RL2: truncated BPTT length (0: the whole trial)
  double rl2_clip = 0.2;                   // RL2: PPO clip range
  double gae_lambda = 0.95;                // RL2: GAE lambda
  std::string rl2_credit = "trial";        // RL2: trial (returns cross episodes) | episode
  std::string rl2_baseline = "linear";     // RL2: linear (feature baseline) | recurrent
  std::string rl2_baseline_fit = "batch";  // RL2: linear baseline fit on the batch | per task
  bool rl2_normalize_advantages = false;   // RL2: standardise advantages per task
  double rl2_entropy = 0.0;                // RL2: weight of the entropy bonus in the loss
  double rl2_init_std = 1.0;               // RL2: initial action std
  bool rl2_reward_input = true;            // RL2: false zeroes the previous-reward input
  std::string rl2_boundary_input = "zeros";  // RL2: an episode's first step in a trial sees
                                             // zeros (ProMP, garage) | previous (last a, r, d=1)

  // ---- ProMP and E-MAML (on-policy; meta_batch, lr, gamma and gae_lambda are shared) ----
  int maml_rollouts = 20;            // ProMP/E-MAML: episodes per task and phase
  int maml_inner_steps = 1;          // ProMP/E-MAML: inner gradient steps (phases = this + 1)
  double maml_inner_lr = 0.1;        // ProMP/E-MAML: inner step size alpha
  bool maml_first_order = false;     // ProMP/E-MAML: inner gradient held constant (an ablation)
  int maml_hidden = 64;              // ProMP/E-MAML: width of the policy's hidden layers
  int maml_depth = 2;                // ProMP/E-MAML: hidden layers (tanh)
  double maml_init_std = 1.0;        // ProMP/E-MAML: initial action std, in the policy's units
  double maml_action_scale = 10.0;   // ProMP/E-MAML: the policy acts in [-s, s], the env gets a / s
  int maml_task_chunk = 0;           // ProMP/E-MAML: tasks per tape in the outer update (0: all)
  int promp_steps = 5;               // ProMP: outer Adam steps per iteration
  double promp_clip = 0.3;           // ProMP: PPO clip range of the outer objective
  double promp_kl_penalty = 5e-4;    // ProMP: weight of KL(pi_old || pi) on pre-update samples
  double emaml_trust_region = 0.01;  // E-MAML: TRPO's bound on the post-update KL
  int emaml_cg_iters = 10;           // E-MAML: conjugate-gradient iterations
  double emaml_backtrack_ratio = 0.8;  // E-MAML: line-search shrink per backtrack
  int emaml_max_backtracks = 15;       // E-MAML: line-search steps before the step is rejected
  bool emaml_exploration = true;       // E-MAML: the exploration term (false: MAML-TRPO)

  // ---- meta-training loop (PEARL Alg. 1) ----
  int num_iterations = 500;                // meta-training iterations
  int num_initial_steps = 2000;            // steps per train task before training, prior z
  int num_tasks_sample = 5;                // tasks collected per iteration
  int num_steps_prior = 400;               // steps with z from the prior
  int num_steps_posterior = 0;             // steps with the posterior, into both buffers
  int num_extra_rl_steps_posterior = 600;  // steps with the posterior, RL buffer only
  int num_train_steps_per_itr = 2000;      // gradient steps per iteration
  int meta_batch = 16;                     // tasks per gradient step (ProMP/E-MAML: per iteration)
  int batch_size = 256;                    // RL transitions per task per gradient step
  int embedding_batch_size = 64;           // context transitions per task per gradient step
  int traj_batch_size = 1;    // OCEAN: whole trajectories per task for the local encoder; the
                              // batch_size RL rows are drawn from their valid steps
  int max_path_length = 200;  // trajectory cap, at least the task's episode length
  bool sample_tasks_with_replacement = true;  // PEARL: with; OCEAN: without
  int replay_buffer_size = 1000000;           // transitions kept per task

  // ---- evaluation (PEARL's protocol) ----
  int num_evals = 1;             // evaluation runs per task
  int num_steps_per_eval = 600;  // steps per evaluation run (several trajectories)
  int num_exp_traj_eval = 1;     // trajectories before the posterior is used
  int num_eval_train_tasks = 5;  // train tasks evaluated per iteration (0: none)
  int eval_every = 1;            // evaluate every N iterations

  // ---- infrastructure ----
  int threads = 1;                       // threads for matrix products (1 or 2 here)
  int checkpoint_every = 10;             // iterations between checkpoints (0: only at the end)
  std::string run_dir = "runs/default";  // where config, tasks, metrics, checkpoints go
};

/// Every field as JSON.
nlohmann::json to_json(const Config& config);
/// Overwrites the fields present in `j`; an unknown key or wrong type throws, naming the key.
void apply_json(Config& config, const nlohmann::json& j);
/// Applies one `key=value` override; the value is parsed as the field's type (JSON for
/// task_params and latent). Throws std::invalid_argument naming the key on any problem.
void apply_override(Config& config, const std::string& assignment);
/// Checks values (ranges, enumerations); throws std::invalid_argument naming the field.
void validate(const Config& config);
/// One line per field: name, default, help.
std::string help();
/// Loads a JSON config file (plus `extends`: a preset file it starts from, relative to it).
Config load_config(const std::string& path);

}  // namespace ocean::bench
