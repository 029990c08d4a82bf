#include "bench/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "agents/nn/parallel.h"
#include "agents/nn/serialize.h"
#include "bench/agent_factory.h"
#include "bench/checkpoint.h"
#include "bench/version.h"
#include "ocean/latent_space.h"
#include "tasks/registry.h"

namespace ocean::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void write_json(const std::string& path, const nlohmann::json& j) {
  nn::write_file_atomic(path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

// Whether the JSON file at `path` is `config` but for its run_dir.
bool same_but_run_dir(const std::string& path, nlohmann::json config) {
  if (!std::filesystem::exists(path)) return false;
  try {
    nlohmann::json saved = nlohmann::json::parse(read_file(path));
    saved.erase("run_dir");
    config.erase("run_dir");
    return saved == config;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// tasks.json must hold the task set that the config gives: it is what results files cite.
void check_tasks_file(const std::string& path, const tasks::TaskSet& expected) {
  nlohmann::json saved;
  tasks::TaskSet parsed;
  try {
    saved = nlohmann::json::parse(read_file(path));
    from_json(saved, parsed);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a task set (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": not a task set (" + e.what() + ")");
  }
  nlohmann::json now, back;
  to_json(now, expected);
  to_json(back, parsed);
  if (back != now)
    throw std::runtime_error(path +
                             ": differs from the task set that config.json's task, task_params "
                             "and seed give (edited, or from another run)");
}

// A cap below the episode would cut every episode before its later goal switches, and a
// replay buffer must hold one trajectory.
void check_episode_length(const Config& c, int max_steps) {
  if (c.max_path_length < max_steps)
    throw std::invalid_argument(
        "config key 'max_path_length': " + std::to_string(c.max_path_length) +
        " is shorter than the " + std::to_string(max_steps) + "-step episodes of task " + c.task +
        " (set it to " + std::to_string(max_steps) +
        ", or shorten the episodes with task_params.max_steps)");
  if (c.replay_buffer_size < max_steps)
    throw std::invalid_argument(
        "config key 'replay_buffer_size': " + std::to_string(c.replay_buffer_size) +
        " holds less than one " + std::to_string(max_steps) + "-step trajectory");
}

std::string format_duration(double s) {
  std::ostringstream out;
  if (s >= 3600) out << int(s / 3600) << "h";
  if (s >= 60) out << int(std::fmod(s, 3600) / 60) << "m";
  out << int(std::fmod(s, 60)) << "s";
  return out.str();
}

}  // namespace

double Evaluation::final_return() const {
  double sum = 0;
  for (const auto& r : returns) {
    const size_t n = std::min(r.size(), size_t(std::max(1, scored)));
    double last = 0;
    for (size_t k = r.size() - n; k < r.size(); ++k) last += r[k];
    sum += last / double(n);
  }
  return returns.empty() ? 0.0 : sum / double(returns.size());
}

std::vector<double> Evaluation::by_block(int size) const {
  std::vector<double> sum, count;
  for (const auto& r : returns)
    for (size_t k = 0; k < r.size(); ++k) {
      const size_t b = k / size_t(size);
      if (b >= sum.size()) sum.resize(b + 1), count.resize(b + 1);
      sum[b] += r[k];
      count[b] += 1;
    }
  for (size_t b = 0; b < sum.size(); ++b) sum[b] /= count[b];
  return sum;
}

double Evaluation::belief_spread() const {
  return ocean::belief_spread(belief_means, belief_vars);
}

std::vector<double> Evaluation::by_trajectory() const {
  std::vector<double> sum, count;
  for (const auto& r : returns)
    for (size_t k = 0; k < r.size(); ++k) {
      if (k >= sum.size()) sum.resize(k + 1), count.resize(k + 1);
      sum[k] += r[k];
      count[k] += 1;
    }
  for (size_t k = 0; k < sum.size(); ++k) sum[k] /= count[k];
  return sum;
}

void check_run_config(const Config& config) {
  validate(config);
  check_episode_length(config,
                       tasks::make_family(config.task, config.task_params)->dims().max_steps);
  const std::string& a = config.agent;  // the latent specs its agent reads (agent_factory.cpp)
  if (a == "pearl" || a == "stochastic-pearl" || a == "ocean" || a == "ocean-rnn")
    LatentSpace::from_json(config.latent, "latent");
  if (a.rfind("ocean", 0) == 0) LatentSpace::from_json(config.local_latent, "local_latent");
}

std::string stopped_note(const std::string& run_dir) {
  return std::filesystem::exists(run_dir + "/checkpoint.bin")
             ? "the run stopped, its last checkpoint is intact"
             : "the run stopped before its first checkpoint (none was written)";
}

Trainer::Trainer(Config config) : Trainer(std::move(config), true) {}

Trainer::~Trainer() = default;

Trainer::Trainer(Config config, bool fresh)
    : config_(std::move(config)),
      rng_tasks_(uint64_t(config_.seed) * 4 + 1),
      rng_act_(uint64_t(config_.seed) * 4 + 2),
      rng_batch_(uint64_t(config_.seed) * 4 + 3),
      rng_train_(uint64_t(config_.seed) * 4 + 4) {
  validate(config_);
  nn::set_num_threads(config_.threads);
  family_ = tasks::make_family(config_.task, config_.task_params);
  task_set_ = family_->sample_tasks(uint64_t(config_.seed));
  tasks::EnvDims dims = family_->dims();
  check_episode_length(config_, dims.max_steps);
  max_path_ = dims.max_steps;
  if (observes_goal(config_)) dims.obs_dim += family_->goal_dim();  // sac-oracle
  Rng init(uint64_t(config_.seed) * 4);
  agent_ = make_agent(config_, dims.obs_dim, dims.act_dim, init);
  obs_.resize(dims.obs_dim);
  next_obs_.resize(dims.obs_dim);
  act_.resize(dims.act_dim);
  on_policy_ = dynamic_cast<OnPolicyAgent*>(agent_.get());
  if (on_policy_) {
    init_on_policy();  // bench/on_policy.cpp
  } else {
    for (const tasks::Task& t : task_set_.train) {
      train_envs_.push_back(make_env(t));
      rl_.emplace_back(dims.obs_dim, dims.act_dim, size_t(config_.replay_buffer_size));
      enc_.emplace_back(dims.obs_dim, dims.act_dim, size_t(config_.replay_buffer_size));
    }
    batch_.tasks = config_.meta_batch;
    batch_.context_rows = config_.embedding_batch_size;
    batch_.rl_rows = config_.batch_size;
    int rl_rows = batch_.tasks * batch_.rl_rows;
    if (agent_->trains_on_trajectories()) {  // OCEAN: traj_batch_size whole trajectories
      batch_.trajectory_length = max_path_;
      batch_.trajectories_per_task = config_.traj_batch_size;
      batch_.trajectory_lengths.resize(size_t(batch_.tasks * config_.traj_batch_size));
      batch_.rl_index.resize(size_t(batch_.tasks * batch_.rl_rows));
      rl_rows = batch_.tasks * config_.traj_batch_size * max_path_;
    }
    batch_.context.resize(batch_.tasks * batch_.context_rows, agent_->context_dim());
    batch_.rl.resize(rl_rows, dims.obs_dim, dims.act_dim);
  }

  std::filesystem::create_directories(config_.run_dir);
  log_ = std::make_unique<MetricsLog>(config_.run_dir);
  if (fresh) {
    // config.json last: a folder that has one is a complete run (resumable).
    nlohmann::json tasks_json;
    to_json(tasks_json, task_set_);
    write_json(config_.run_dir + "/tasks.json", tasks_json);
    // A folder `ocean sweep` prepared holds this config already, its run_dir relative to the
    // sweep: it stays byte for byte as the sweep wrote it.
    const std::string path = config_.run_dir + "/config.json";
    const nlohmann::json config = to_json(config_);
    if (!same_but_run_dir(path, config)) write_json(path, config);
  }
}

std::unique_ptr<Trainer> Trainer::load_run(const std::string& dir, const std::string& checkpoint) {
  Config c = load_config(dir + "/config.json");
  c.run_dir = dir;
  std::unique_ptr<Trainer> t(new Trainer(c, false));
  check_tasks_file(dir + "/tasks.json", t->task_set_);
  if (std::filesystem::exists(checkpoint)) t->load_checkpoint(checkpoint);
  return t;
}

std::unique_ptr<Trainer> Trainer::resume(const std::string& run_dir) {
  if (!std::filesystem::is_directory(run_dir))
    throw std::runtime_error(run_dir + ": no such run folder");
  std::unique_ptr<Trainer> t = load_run(run_dir, run_dir + "/checkpoint.bin");
  t->log_->write();  // rows logged after the checkpoint go; the run logs them again
  return t;
}

std::unique_ptr<Trainer> Trainer::open(const std::string& checkpoint) {
  namespace fs = std::filesystem;
  const fs::path p(checkpoint);
  if (!fs::exists(p))
    throw std::runtime_error(checkpoint + ": no such checkpoint file or run folder");
  const fs::path dir = fs::is_directory(p)   ? p
                       : p.has_parent_path() ? p.parent_path()
                                             : fs::path(".");
  const fs::path ckpt = fs::is_directory(p) ? p / "checkpoint.bin" : p;
  if (!fs::exists(ckpt)) {
    const bool run = fs::exists(dir / "config.json");
    throw std::runtime_error(
        ckpt.string() + ": no checkpoint yet" +
        (run ? "" : " (" + dir.string() + " is not a run folder: no config.json)"));
  }
  if (!fs::is_directory(p)) {  // a file: a checkpoint, in its run folder (config.json, tasks.json)
    char magic[9] = {};
    std::ifstream(ckpt, std::ios::binary).read(magic, sizeof magic);
    if (!fs::is_regular_file(ckpt) || std::string_view(magic, sizeof magic) != "OCEANCKPT")
      throw std::runtime_error(checkpoint +
                               ": not an ocean checkpoint (no OCEANCKPT header); give a "
                               "checkpoint.bin or its run folder");
    if (!fs::exists(dir / "config.json"))
      throw std::runtime_error(checkpoint + ": its folder " + dir.string() +
                               " has no config.json (a checkpoint is read in its run folder)");
  }
  return load_run(dir.string(), ckpt.string());
}

std::unique_ptr<tasks::Env> Trainer::make_env(const tasks::Task& task) const {
  std::unique_ptr<tasks::Env> env = family_->make_env(task);
  env->set_observe_goal(observes_goal(config_));
  return env;
}

Trainer::Rollout Trainer::rollout(tasks::Env& env, uint64_t env_seed, bool deterministic, Rng& rng,
                                  ReplayBuffer* rl, ReplayBuffer* enc, const StepLog* log) {
  Rollout r;
  env.reset(env_seed, obs_.data());
  agent_->start_trajectory(rng);
  for (int t = 0; t < max_path_; ++t) {
    agent_->act(obs_.data(), deterministic, rng, act_.data());
    const tasks::StepResult s = env.step(act_.data(), next_obs_.data());
    if (log) {
      std::ostream& o = *log->out;
      o << log->task << ',' << log->run << ',' << log->trajectory << ',' << t << ','
        << env.info().stage;
      for (float v : obs_) o << ',' << v;
      for (float v : act_) o << ',' << v;
      o << ',' << s.reward << '\n';
    }
    const bool last = s.terminated || s.truncated || t + 1 == max_path_;
    agent_->observe(obs_.data(), act_.data(), s.reward, next_obs_.data(), s.terminated, rng);
    // The RL learner trains on the shaped reward; context rows carry the task's reward.
    if (rl)
      rl->add(obs_.data(), act_.data(), s.shaped_reward, next_obs_.data(), s.terminated, last,
              s.reward);
    if (enc)
      enc->add(obs_.data(), act_.data(), s.shaped_reward, next_obs_.data(), s.terminated, last,
               s.reward);
    r.ret += s.reward;
    ++r.steps;
    std::swap(obs_, next_obs_);
    if (last) break;
  }
  return r;
}

// PEARL's collect_data: from the prior, whole trajectories until `steps` are collected; with
// `update_posterior` the posterior is re-inferred after each trajectory from a context batch of
// the task's encoder buffer.
void Trainer::collect(int task, int steps, bool update_posterior, bool add_to_enc) {
  agent_->reset_belief();
  nn::Mat context(config_.embedding_batch_size, agent_->context_dim());
  for (int n = 0; n < steps;) {
    const Rollout r = rollout(*train_envs_[task], next_env_seed(), false, rng_act_, &rl_[task],
                              add_to_enc ? &enc_[task] : nullptr);
    n += r.steps;
    env_steps_ += r.steps;
    if (update_posterior && enc_[task].size() > 0) {
      enc_[task].sample_context(rng_batch_, config_.embedding_batch_size,
                                config_.use_next_obs_in_context, context, 0);
      agent_->infer_posterior(context);
    }
  }
}

Evaluation Trainer::evaluate(const std::vector<tasks::Task>& tasks, uint64_t seed,
                             std::ostream* trajectories, std::optional<bool> mean_action) {
  const bool deterministic = mean_action.value_or(on_policy_ == nullptr);
  const bool trial = on_policy_ != nullptr;  // RL2: the trial it trains on
  const bool maml = maml_style();            // ProMP, E-MAML: its phases, scored on the last
  const int episodes =
      maml ? on_policy_->trials_per_task() * on_policy_->phases() : config_.episodes_per_trial;
  Rng rng(seed);
  uint64_t resets = 0;  // env resets: eval_env_seed(seed, resets)
  Evaluation e;
  if (maml) e.scored = on_policy_->trials_per_task();
  std::unique_ptr<tasks::Env> env;
  if (trajectories) {
    trajectories->precision(9);  // a float's value survives the round trip
    *trajectories << "task,run,trajectory,step,stage";
    for (size_t j = 0; j < obs_.size(); ++j) *trajectories << ",obs_" << j;
    for (size_t j = 0; j < act_.size(); ++j) *trajectories << ",action_" << j;
    *trajectories << ",reward\n";
  }
  StepLog log{trajectories};
  for (const tasks::Task& task : tasks) {
    if (!env) env = make_env(task);
    for (int run = 0; run < config_.num_evals; ++run) {
      env->set_task(task);  // each run starts the task's schedule afresh (OCEAN's reset_task)
      std::vector<double> returns;
      agent_->reset_belief();
      for (int n = 0; trial ? int(returns.size()) < episodes : n < config_.num_steps_per_eval;) {
        log.run = run;
        log.trajectory = int(returns.size());
        const Rollout r = rollout(*env, eval_env_seed(seed, resets++), deterministic, rng, nullptr,
                                  nullptr, trajectories ? &log : nullptr);
        n += r.steps;
        returns.push_back(r.ret);
        // A MAML agent takes its inner step once a phase's episodes are in.
        if (maml || int(returns.size()) >= config_.num_exp_traj_eval)
          agent_->infer_posterior_from_online_context();
      }
      e.returns.push_back(std::move(returns));
      std::vector<double> mean, var;
      if (agent_->belief_moments(mean, var)) {
        e.belief_means.push_back(std::move(mean));
        e.belief_vars.push_back(std::move(var));
      }
    }
    ++log.task;
  }
  return e;
}

void Trainer::train_step(Row& sums) {
  const int T = config_.meta_batch, n = batch_.context_rows, B = batch_.rl_rows;
  const int num_train = int(task_set_.train.size());
  for (int k = 0; k < T; ++k) {
    const int task = int(rng_batch_.below(uint64_t(num_train)));  // PEARL: with replacement
    enc_[task].sample_context(rng_batch_, n, config_.use_next_obs_in_context, batch_.context,
                              k * n);
    if (batch_.trajectory_length > 0) {  // OCEAN's random_batch with traj_batch_size K
      const int K = batch_.trajectories_per_task, L = batch_.trajectory_length;
      int* lengths = &batch_.trajectory_lengths[size_t(k * K)];
      rl_[task].sample_trajectories(rng_batch_, K, L, batch_.rl, k * K * L, lengths);
      sample_valid_steps(rng_batch_, std::span<const int>(lengths, size_t(K)), L, k * K * L, B / K,
                         &batch_.rl_index[size_t(k * B)]);
    } else {
      rl_[task].sample(rng_batch_, B, batch_.rl, k * B);
    }
  }
  const TrainStats stats = agent_->train(batch_, rng_train_);
  for (const auto& [k, v] : stats) sums[k] += v;
  ++train_steps_;
}

int Trainer::draw_task() {
  const int num_train = int(task_set_.train.size());
  if (config_.sample_tasks_with_replacement) return int(rng_tasks_.below(uint64_t(num_train)));
  if (task_order_.empty()) {  // OCEAN: without replacement, a fresh shuffled pass when one runs out
    for (int k = num_train - 1; k >= 0; --k) task_order_.push_back(k);
    for (int k = num_train - 1; k > 0; --k)
      std::swap(task_order_[k], task_order_[rng_tasks_.below(uint64_t(k + 1))]);
  }
  const int task = task_order_.back();
  task_order_.pop_back();
  return task;
}

// PEARL Alg. 1, lines 3-13: collection into the replay buffers, then the gradient steps.
void Trainer::off_policy_iteration(Row& metrics, Row& timing) {
  const int num_train = int(task_set_.train.size());
  const auto t0 = Clock::now();
  // A visit to a task restarts its schedule (OCEAN's reset_task); it matters only when the
  // schedule does not restart with every episode (schedule_restarts_each_episode false).
  auto visit = [&](int task) { train_envs_[task]->set_task(task_set_.train[size_t(task)]); };
  if (iteration_ == 0)  // PEARL: every train task collects from the prior first
    for (int task = 0; task < num_train; ++task) {
      visit(task);
      collect(task, config_.num_initial_steps, false, true);
    }
  for (int i = 0; i < config_.num_tasks_sample; ++i) {
    const int task = draw_task();
    visit(task);
    enc_[task].clear();
    if (config_.num_steps_prior > 0) collect(task, config_.num_steps_prior, false, true);
    if (config_.num_steps_posterior > 0) collect(task, config_.num_steps_posterior, true, true);
    if (config_.num_extra_rl_steps_posterior > 0)
      collect(task, config_.num_extra_rl_steps_posterior, true, false);
  }
  const double sample_s = seconds_since(t0);

  const auto t1 = Clock::now();
  Row sums;
  try {
    for (int s = 0; s < config_.num_train_steps_per_itr; ++s) train_step(sums);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("iteration " + std::to_string(iteration_) + ", train step " +
                             std::to_string(train_steps_) + ": " + e.what() + "; " +
                             stopped_note(config_.run_dir));
  }
  const double train_s = seconds_since(t1);
  for (const auto& [k, v] : sums) metrics[k] = v / std::max(1, config_.num_train_steps_per_itr);
  timing["sample_seconds"] = sample_s;
  timing["train_seconds"] = train_s;
  timing["updates_per_second"] = config_.num_train_steps_per_itr / std::max(train_s, 1e-9);
}

void Trainer::run(std::ostream& progress, int stop_after) {
  const int last = stop_after >= 0 ? std::min(config_.num_iterations, iteration_ + stop_after)
                                   : config_.num_iterations;
  const auto run_start = Clock::now();
  const int first = iteration_;
  {  // which program trained which iterations: one line per invocation
    const std::time_t now = std::time(nullptr);
    char when[32];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    std::ofstream(config_.run_dir + "/invocations.txt", std::ios::app)
        << when << "  iterations " << first << " -> " << last << "  ocean " << program_version()
        << "  threads " << config_.threads << "\n";
  }
  while (iteration_ < last) {
    Row metrics, timing;
    const long steps_before = env_steps_;
    if (on_policy_)
      on_policy_iteration(metrics, timing);  // bench/on_policy.cpp
    else
      off_policy_iteration(metrics, timing);
    const double sample_s = timing["sample_seconds"], train_s = timing["train_seconds"];

    const auto t2 = Clock::now();
    ++iteration_;
    metrics["iteration"] = iteration_;
    metrics["env_steps"] = double(env_steps_);
    metrics["train_steps"] = double(train_steps_);
    if (iteration_ % config_.eval_every == 0 || iteration_ == config_.num_iterations) {
      const uint64_t seed = eval_seed();
      const Evaluation test = evaluate(task_set_.test, seed);
      metrics["test_return"] = test.final_return();
      const std::vector<double> by = test.by_trajectory();
      for (size_t k = 0; k < by.size(); ++k)
        metrics["test_return_traj" + std::to_string(k)] = by[k];
      if (const double spread = test.belief_spread(); std::isfinite(spread))
        metrics["belief_spread"] = spread;
      if (maml_style()) {  // pre- and post-update (ProMP's Step_j-AverageReturn on test tasks)
        const std::vector<double> steps = test.by_block(on_policy_->trials_per_task());
        for (size_t j = 0; j < steps.size(); ++j)
          metrics["test_return_step" + std::to_string(j)] = steps[j];
      }
      if (config_.num_eval_train_tasks > 0) {
        const size_t n =
            std::min<size_t>(size_t(config_.num_eval_train_tasks), task_set_.train.size());
        const std::vector<tasks::Task> subset(task_set_.train.begin(),
                                              task_set_.train.begin() + long(n));
        metrics["train_return"] = evaluate(subset, seed + 1).final_return();
      }
      // RL2's mean-action returns; a MAML agent's inner step needs sampled actions (the
      // likelihood-ratio gradient of a mean action is zero for the mean).
      if (on_policy_ && !maml_style()) evaluate_mean_action(metrics, seed + 2);
    }
    const double eval_s = seconds_since(t2);
    timing["iteration"] = iteration_;
    timing["eval_seconds"] = eval_s;
    timing["env_steps_per_second"] = double(env_steps_ - steps_before) / std::max(sample_s, 1e-9);
    log_->append(metrics, timing);
    if ((config_.checkpoint_every > 0 && iteration_ % config_.checkpoint_every == 0) ||
        iteration_ == last)
      save_checkpoint();

    const double elapsed = seconds_since(run_start);
    const double eta = elapsed / (iteration_ - first) * (last - iteration_);
    progress << "iter " << iteration_ << "/" << config_.num_iterations << "  env steps "
             << env_steps_;
    if (metrics.count("test_return"))
      progress << "  test return " << std::fixed << std::setprecision(2) << metrics["test_return"];
    progress << std::defaultfloat << std::setprecision(3) << "  (sample " << sample_s << "s, train "
             << train_s << "s, eval " << eval_s << "s)  ETA " << format_duration(eta) << std::endl;
  }
  // A run of 0 iterations is complete too: its checkpoint holds the untrained agent, which
  // `ocean eval` evaluates (and a sweep counts the run done).
  if (config_.num_iterations == 0 && iteration_ == 0 &&
      !std::filesystem::exists(config_.run_dir + "/checkpoint.bin"))
    save_checkpoint();
}

}  // namespace ocean::bench
