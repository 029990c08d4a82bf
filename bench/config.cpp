#include "bench/config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "bench/json_file.h"

namespace ocean::bench {
namespace {

using Json = nlohmann::json;
using Ref = std::variant<int*, double*, bool*, std::string*, Json*>;

struct Field {
  const char* name;
  Ref ref;
  const char* help;
};

// The single list of fields: serialisation, overrides and help are all derived from it.
std::vector<Field> fields(Config& c) {
  return {
      {"comment", &c.comment, "free text: where the values come from (ignored by training)"},
      {"task", &c.task, "registered task family (see `ocean tasks`)"},
      {"task_params", &c.task_params, "the family's parameters (JSON object)"},
      {"seed", &c.seed, "seeds task sets, networks, sampling"},
      {"agent", &c.agent,
       "pearl | stochastic-pearl | ocean | ocean-rnn | ocean-no-global | rl2 | promp | emaml | sac "
       "(no latent) | sac-oracle (no latent, observes the active goal) | zero-action (standing "
       "still)"},
      {"critic", &c.critic, "v (PEARL's SAC v1) | twin_q (SAC v2, learned alpha)"},
      {"latent", &c.latent, "global latent space: list of {family, groups, dim}"},
      {"product", &c.product, "product of experts: plain (PEARL) | weighted (OCEAN)"},
      {"unit_kl", &c.unit_kl,
       "global KL on each context's own factor, summed, not on their product (OCEAN's --unitkl)"},
      {"stochastic_pearl_resample", &c.stochastic_pearl_resample,
       "stochastic-pearl: z redrawn every step (paper) | every temporal_resolution steps "
       "(OCEAN's --resample_in_traj); training uses one z per task"},
      {"net_size", &c.net_size, "width of policy and critic hidden layers"},
      {"net_depth", &c.net_depth, "hidden layers of policy and critics"},
      {"encoder_size", &c.encoder_size, "width of the context encoder's hidden layers"},
      {"encoder_depth", &c.encoder_depth, "hidden layers of the context encoder"},
      {"use_next_obs_in_context", &c.use_next_obs_in_context, "context rows [s, a, r, s']"},
      {"local_latent", &c.local_latent, "OCEAN: local latent space (list of blocks)"},
      {"local_hidden", &c.local_hidden,
       "OCEAN: hidden width H of the local encoder (VRNN; w/ RNN: its MLP and LSTM)"},
      {"temporal_resolution", &c.temporal_resolution, "OCEAN: steps per local latent refresh"},
      {"tr_input", &c.tr_input, "OCEAN: every (each tr-th transition) | block (tr together)"},
      {"lr", &c.lr, "Adam learning rate of every network"},
      {"gamma", &c.gamma, "discount"},
      {"tau", &c.tau, "Polyak rate of the target networks"},
      {"reward_scale", &c.reward_scale, "multiplies rewards in the critic target"},
      {"kl_lambda", &c.kl_lambda, "weight of the KL of the latent posterior"},
      {"policy_mean_reg", &c.policy_mean_reg, "weight of mean(mu^2) in the policy loss"},
      {"policy_std_reg", &c.policy_std_reg, "weight of mean(log sigma^2) in the policy loss"},
      {"max_grad_norm", &c.max_grad_norm, "clip each network's gradient norm (0: off)"},
      {"episodes_per_trial", &c.episodes_per_trial,
       "RL2: episodes per trial (hidden state reset only at a trial's start)"},
      {"rl2_cell", &c.rl2_cell, "RL2: gru | lstm"},
      {"rl2_hidden", &c.rl2_hidden, "RL2: width of the recurrent cell"},
      {"rl2_trials", &c.rl2_trials, "RL2: trials collected per iteration"},
      {"rl2_epochs", &c.rl2_epochs, "RL2: PPO epochs per iteration"},
      {"rl2_minibatch", &c.rl2_minibatch, "RL2: trials per Adam step (0: all, one per epoch)"},
      {"rl2_bptt", &c.rl2_bptt, "RL2: truncated BPTT length in steps (0: the whole trial)"},
      {"rl2_clip", &c.rl2_clip, "RL2: PPO clip range epsilon"},
      {"gae_lambda", &c.gae_lambda, "RL2, ProMP, E-MAML: GAE lambda"},
      {"rl2_credit", &c.rl2_credit,
       "RL2: trial (returns, GAE across the trial) | episode (cut at episode ends, ProMP)"},
      {"rl2_baseline", &c.rl2_baseline, "RL2: linear (feature baseline) | recurrent (learned)"},
      {"rl2_baseline_fit", &c.rl2_baseline_fit,
       "RL2: linear baseline fit on the batch (garage) | per task (ProMP)"},
      {"rl2_normalize_advantages", &c.rl2_normalize_advantages,
       "RL2: standardise advantages per task (ProMP)"},
      {"rl2_entropy", &c.rl2_entropy, "RL2: weight of the policy entropy subtracted from the loss"},
      {"rl2_init_std", &c.rl2_init_std, "RL2: initial action std"},
      {"rl2_reward_input", &c.rl2_reward_input, "RL2: false zeroes the previous-reward input"},
      {"rl2_boundary_input", &c.rl2_boundary_input,
       "RL2: an episode's first step inside a trial gets zeros as previous action, reward and "
       "done (ProMP's and garage's reset observation) | previous (the last episode's, done 1)"},
      {"maml_rollouts", &c.maml_rollouts,
       "ProMP/E-MAML: episodes per task and phase (ProMP's rollouts_per_meta_task)"},
      {"maml_inner_steps", &c.maml_inner_steps,
       "ProMP/E-MAML: inner gradient steps (a phase of episodes before each, one after)"},
      {"maml_inner_lr", &c.maml_inner_lr, "ProMP/E-MAML: inner step size alpha"},
      {"maml_first_order", &c.maml_first_order,
       "ProMP/E-MAML: the inner gradient held constant in the meta-gradient (first-order "
       "ablation)"},
      {"maml_hidden", &c.maml_hidden, "ProMP/E-MAML: width of the policy's hidden layers"},
      {"maml_depth", &c.maml_depth, "ProMP/E-MAML: hidden layers of the policy (tanh)"},
      {"maml_init_std", &c.maml_init_std,
       "ProMP/E-MAML: initial action std, in the policy's units"},
      {"maml_action_scale", &c.maml_action_scale,
       "ProMP/E-MAML: the policy acts in [-s, s] and the env gets a / s (ProMP's normalize, 10)"},
      {"maml_task_chunk", &c.maml_task_chunk,
       "ProMP/E-MAML: tasks per tape for the outer objective, its gradient and the line search, "
       "0 all (the same numbers up to float rounding, that tape in about k/meta_batch of the "
       "memory; E-MAML's curvature graphs, a tape per task, are held whatever k)"},
      {"promp_steps", &c.promp_steps, "ProMP: outer Adam steps per iteration (num_promp_steps)"},
      {"promp_clip", &c.promp_clip, "ProMP: PPO clip range of the outer objective"},
      {"promp_kl_penalty", &c.promp_kl_penalty,
       "ProMP: weight of KL(pi_old || pi_theta) on the pre-update samples"},
      {"emaml_trust_region", &c.emaml_trust_region,
       "E-MAML: TRPO's bound on the mean post-update KL (step_size)"},
      {"emaml_cg_iters", &c.emaml_cg_iters, "E-MAML: conjugate-gradient iterations"},
      {"emaml_backtrack_ratio", &c.emaml_backtrack_ratio, "E-MAML: line-search shrink factor"},
      {"emaml_max_backtracks", &c.emaml_max_backtracks,
       "E-MAML: line-search steps before the step is rejected"},
      {"emaml_exploration", &c.emaml_exploration,
       "E-MAML: the exploration term on the pre-update log-likelihood (false: MAML-TRPO)"},
      {"num_iterations", &c.num_iterations, "meta-training iterations"},
      {"num_initial_steps", &c.num_initial_steps, "steps per train task before training"},
      {"num_tasks_sample", &c.num_tasks_sample, "tasks collected per iteration"},
      {"num_steps_prior", &c.num_steps_prior, "steps with z from the prior"},
      {"num_steps_posterior", &c.num_steps_posterior, "posterior steps into both buffers"},
      {"num_extra_rl_steps_posterior", &c.num_extra_rl_steps_posterior,
       "posterior steps into the RL buffer only"},
      {"num_train_steps_per_itr", &c.num_train_steps_per_itr, "gradient steps per iteration"},
      {"meta_batch", &c.meta_batch, "tasks per gradient step (ProMP/E-MAML: per iteration)"},
      {"batch_size", &c.batch_size, "RL transitions per task per gradient step"},
      {"embedding_batch_size", &c.embedding_batch_size, "context transitions per task"},
      {"traj_batch_size", &c.traj_batch_size,
       "OCEAN: trajectories per task the local encoder runs over; batch_size / traj_batch_size "
       "RL rows are drawn from each one's valid steps"},
      {"max_path_length", &c.max_path_length,
       "trajectory cap; a value below the task's episode length is refused"},
      {"sample_tasks_with_replacement", &c.sample_tasks_with_replacement,
       "PEARL: true; OCEAN: false"},
      {"replay_buffer_size", &c.replay_buffer_size, "transitions kept per task"},
      {"num_evals", &c.num_evals, "evaluation runs per task"},
      {"num_steps_per_eval", &c.num_steps_per_eval, "steps per evaluation run"},
      {"num_exp_traj_eval", &c.num_exp_traj_eval, "trajectories before the posterior is used"},
      {"num_eval_train_tasks", &c.num_eval_train_tasks, "train tasks evaluated per iteration"},
      {"eval_every", &c.eval_every, "evaluate every N iterations"},
      {"threads", &c.threads, "threads for matrix products"},
      {"checkpoint_every", &c.checkpoint_every, "iterations between checkpoints (0: at the end)"},
      {"run_dir", &c.run_dir, "where config, tasks, metrics, checkpoints go"},
  };
}

Field* find(std::vector<Field>& fs, const std::string& key) {
  for (Field& f : fs)
    if (key == f.name) return &f;
  return nullptr;
}

[[noreturn]] void unknown(const std::string& key) {
  throw std::invalid_argument("unknown config key '" + key + "' (see `ocean train --help`)");
}

void assign(Field& f, const Json& v) {
  const std::string key = f.name;
  auto bad = [&](const char* type) {
    throw std::invalid_argument("config key '" + key + "': expected " + type + ", got " + v.dump());
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, int>) {
          if (!v.is_number_integer()) bad("an integer");
          // Past int64 an unsigned value would wrap to a negative one: refuse it as it is.
          if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT32_MAX))
            bad("a 32-bit integer");
          const auto x = v.get<int64_t>();
          if (x < INT32_MIN || x > INT32_MAX) bad("a 32-bit integer");
          *p = static_cast<int>(x);
        } else if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) bad("a number");
          *p = v.get<double>();
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) bad("true or false");
          *p = v.get<bool>();
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (!v.is_string()) bad("a string");
          *p = v.get<std::string>();
        } else {
          *p = v;
        }
      },
      f.ref);
}

Json read_json_file(const std::string& path) {
  std::ifstream in = open_input(path, "a config file");
  try {
    return parse_json_strict<Json>(in, path);
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw std::invalid_argument(path + ": invalid JSON: " + e.what());
  }
}

}  // namespace

Json to_json(const Config& config) {
  Config copy = config;
  Json j = Json::object();
  for (Field& f : fields(copy)) std::visit([&](auto* p) { j[f.name] = *p; }, f.ref);
  return j;
}

void apply_json(Config& config, const Json& j) {
  if (!j.is_object()) throw std::invalid_argument("config: expected a JSON object");
  std::vector<Field> fs = fields(config);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "extends") continue;
    Field* f = find(fs, it.key());
    if (!f) unknown(it.key());
    assign(*f, it.value());
  }
}

void apply_override(Config& config, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("override '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  std::vector<Field> fs = fields(config);
  Field* f = find(fs, key);
  if (!f) unknown(key);
  Json v;
  if (std::holds_alternative<std::string*>(f->ref)) {
    v = text;
  } else {
    try {
      v = Json::parse(text);
    } catch (const Json::exception&) {  // parse_error, or out_of_range for 1e999
      throw std::invalid_argument("config key '" + key + "': cannot parse value '" + text + "'");
    }
  }
  assign(*f, v);
}

void validate(const Config& c) {
  auto require = [](bool ok, const char* key, const std::string& why) {
    if (!ok) throw std::invalid_argument(std::string("config key '") + key + "': " + why);
  };
  auto positive = [&](int v, const char* key) {
    require(v > 0, key, "must be positive, got " + std::to_string(v));
  };
  auto non_negative = [&](auto v, const char* key) {
    require(v >= 0, key, "must be non-negative, got " + std::to_string(v));
  };
  require(c.agent == "pearl" || c.agent == "stochastic-pearl" || c.agent == "ocean" ||
              c.agent == "ocean-rnn" || c.agent == "ocean-no-global" || c.agent == "rl2" ||
              c.agent == "promp" || c.agent == "emaml" || c.agent == "sac" ||
              c.agent == "sac-oracle" || c.agent == "zero-action",
          "agent",
          "unknown agent '" + c.agent +
              "' (expected pearl, stochastic-pearl, ocean, ocean-rnn, ocean-no-global, rl2, promp, "
              "emaml, sac, sac-oracle, zero-action)");
  auto one_of = [&](const std::string& v, const char* key, const char* a, const char* b) {
    require(v == a || v == b, key, "unknown value '" + v + "' (expected " + a + ", " + b + ")");
  };
  one_of(c.rl2_cell, "rl2_cell", "gru", "lstm");
  one_of(c.rl2_credit, "rl2_credit", "trial", "episode");
  one_of(c.rl2_baseline, "rl2_baseline", "linear", "recurrent");
  one_of(c.rl2_baseline_fit, "rl2_baseline_fit", "batch", "task");
  one_of(c.rl2_boundary_input, "rl2_boundary_input", "zeros", "previous");
  require(c.episodes_per_trial >= 1, "episodes_per_trial", "must be at least 1");
  require(c.rl2_hidden > 0, "rl2_hidden", "must be positive");
  require(c.rl2_trials > 0, "rl2_trials", "must be positive");
  require(c.rl2_epochs > 0, "rl2_epochs", "must be positive");
  require(c.rl2_minibatch >= 0, "rl2_minibatch", "must be non-negative");
  require(c.rl2_bptt >= 0, "rl2_bptt", "must be non-negative");
  require(c.rl2_clip > 0, "rl2_clip", "must be positive");
  require(c.gae_lambda >= 0 && c.gae_lambda <= 1, "gae_lambda", "must lie in [0, 1]");
  require(c.rl2_entropy >= 0, "rl2_entropy", "must be non-negative");
  require(c.rl2_init_std > 0, "rl2_init_std", "must be positive");
  require(c.maml_rollouts > 0, "maml_rollouts", "must be positive");
  require(c.maml_inner_steps >= 1, "maml_inner_steps", "must be at least 1");
  require(c.maml_inner_lr >= 0, "maml_inner_lr", "must be non-negative");
  require(c.maml_hidden > 0, "maml_hidden", "must be positive");
  require(c.maml_depth >= 1, "maml_depth", "must be at least 1");
  require(c.maml_init_std > 0, "maml_init_std", "must be positive");
  require(c.maml_action_scale > 0, "maml_action_scale", "must be positive");
  require(c.maml_task_chunk >= 0, "maml_task_chunk", "must be non-negative (0: all tasks)");
  require(c.promp_steps > 0, "promp_steps", "must be positive");
  require(c.promp_clip > 0, "promp_clip", "must be positive");
  require(c.promp_kl_penalty >= 0, "promp_kl_penalty", "must be non-negative");
  require(c.emaml_trust_region > 0, "emaml_trust_region", "must be positive");
  require(c.emaml_cg_iters > 0, "emaml_cg_iters", "must be positive");
  require(c.emaml_backtrack_ratio > 0 && c.emaml_backtrack_ratio < 1, "emaml_backtrack_ratio",
          "must lie in (0, 1)");
  require(c.emaml_max_backtracks > 0, "emaml_max_backtracks", "must be positive");
  require(c.tr_input == "every" || c.tr_input == "block", "tr_input",
          "unknown input mode '" + c.tr_input + "' (expected every, block)");
  require(
      c.stochastic_pearl_resample == "step" || c.stochastic_pearl_resample == "temporal_resolution",
      "stochastic_pearl_resample",
      "unknown mode '" + c.stochastic_pearl_resample + "' (expected step, temporal_resolution)");
  non_negative(c.seed, "seed");
  require(c.temporal_resolution >= 1, "temporal_resolution", "must be at least 1");
  positive(c.local_hidden, "local_hidden");
  require(c.local_latent.is_array(), "local_latent", "must be a JSON list of blocks");
  require(c.critic == "v" || c.critic == "twin_q", "critic",
          "unknown critic '" + c.critic + "' (expected v, twin_q)");
  require(c.product == "plain" || c.product == "weighted", "product",
          "unknown product '" + c.product + "' (expected plain, weighted)");
  require(c.task_params.is_object(), "task_params", "must be a JSON object");
  require(c.latent.is_array(), "latent", "must be a JSON list of blocks");
  positive(c.net_size, "net_size");
  positive(c.net_depth, "net_depth");
  positive(c.encoder_size, "encoder_size");
  positive(c.encoder_depth, "encoder_depth");
  require(c.lr > 0, "lr", "must be positive");
  require(c.gamma >= 0 && c.gamma <= 1, "gamma", "must lie in [0, 1]");
  require(c.tau > 0 && c.tau <= 1, "tau", "must lie in (0, 1]");
  require(c.reward_scale > 0, "reward_scale", "must be positive");
  non_negative(c.kl_lambda, "kl_lambda");
  non_negative(c.policy_mean_reg, "policy_mean_reg");
  non_negative(c.policy_std_reg, "policy_std_reg");
  non_negative(c.max_grad_norm, "max_grad_norm");
  non_negative(c.num_iterations, "num_iterations");
  // Every train task's buffers must hold data before the first gradient step samples them.
  positive(c.num_initial_steps, "num_initial_steps");
  non_negative(c.num_tasks_sample, "num_tasks_sample");
  non_negative(c.num_steps_prior, "num_steps_prior");
  non_negative(c.num_steps_posterior, "num_steps_posterior");
  non_negative(c.num_extra_rl_steps_posterior, "num_extra_rl_steps_posterior");
  // A visit clears the task's encoder buffer; only these two phases refill it.
  require(c.num_tasks_sample == 0 || c.num_steps_prior + c.num_steps_posterior > 0,
          "num_steps_prior",
          "and num_steps_posterior are both 0: each visited task's encoder buffer would be "
          "cleared and left empty");
  non_negative(c.num_train_steps_per_itr, "num_train_steps_per_itr");
  positive(c.meta_batch, "meta_batch");
  positive(c.batch_size, "batch_size");
  positive(c.embedding_batch_size, "embedding_batch_size");
  positive(c.traj_batch_size, "traj_batch_size");
  require(c.batch_size % c.traj_batch_size == 0, "traj_batch_size",
          "must divide batch_size " + std::to_string(c.batch_size));
  positive(c.max_path_length, "max_path_length");
  positive(c.replay_buffer_size, "replay_buffer_size");
  positive(c.num_evals, "num_evals");
  positive(c.num_steps_per_eval, "num_steps_per_eval");
  non_negative(c.num_exp_traj_eval, "num_exp_traj_eval");
  non_negative(c.num_eval_train_tasks, "num_eval_train_tasks");
  positive(c.eval_every, "eval_every");
  require(c.threads >= 1 && c.threads <= 64, "threads", "must lie in [1, 64]");
  non_negative(c.checkpoint_every, "checkpoint_every");
  require(!c.run_dir.empty(), "run_dir", "must not be empty");
}

std::string help() {
  Config c;
  std::ostringstream out;
  for (Field& f : fields(c)) {
    std::string def;
    std::visit([&](auto* p) { def = Json(*p).dump(); }, f.ref);
    out << "  " << f.name << " = " << def << "\n      " << f.help << "\n";
  }
  return out.str();
}

namespace {

// A chain of `extends` longer than this is a cycle (a file extending itself, say).
constexpr int kMaxExtends = 16;

// Applies the file's bases (`extends`: one file, or a list applied in order, each with its own
// chain) and then the file's own keys, so a later file overrides an earlier one.
void apply_file(Config& c, const std::string& path, int depth) {
  const Json j = read_json_file(path);
  if (j.is_object() && j.contains("extends")) {
    const Json& e = j["extends"];
    std::vector<std::string> bases;
    if (e.is_string()) bases.push_back(e.get<std::string>());
    if (e.is_array())
      for (const Json& b : e) bases.push_back(b.is_string() ? b.get<std::string>() : "");
    if (bases.empty() || std::find(bases.begin(), bases.end(), "") != bases.end())
      throw std::invalid_argument(path +
                                  ": 'extends' must name a preset file or a list of preset files");
    if (depth == kMaxExtends)
      throw std::invalid_argument(path + ": 'extends' chain longer than " +
                                  std::to_string(kMaxExtends) + " files (a cycle?)");
    for (const std::string& b : bases)
      apply_file(c, (std::filesystem::path(path).parent_path() / b).string(), depth + 1);
  }
  try {
    apply_json(c, j);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace

Config load_config(const std::string& path) {
  Config c;
  apply_file(c, path, 0);
  return c;
}

}  // namespace ocean::bench
