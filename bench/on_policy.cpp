// The trainer's on-policy branch (RL2): each iteration runs `rl2_trials` trials of
// `episodes_per_trial` episodes side by side on a BatchEnv, each on a train task drawn from the
// fixed train set (with replacement or not, as sample_tasks_with_replacement says), and hands
// them to the agent's update. Everything else
// (evaluation, metrics, checkpoints, resume, the progress line) is the trainer's shared code.
#include <chrono>
#include <stdexcept>

#include "bench/trainer.h"

namespace ocean::bench {

void Trainer::init_on_policy() {
  const tasks::EnvDims dims = family_->dims();
  const int N = config_.rl2_trials;
  std::vector<std::unique_ptr<tasks::Env>> envs;
  for (int i = 0; i < N; ++i) envs.push_back(family_->make_env(task_set_.train[0]));
  trial_envs_ = std::make_unique<tasks::BatchEnv>(std::move(envs), config_.threads);
  trials_.resize(N, config_.episodes_per_trial * max_path_, dims.obs_dim, dims.act_dim);
  trial_act_.resize(size_t(N) * size_t(dims.act_dim));
}

double Trainer::collect_trials() {
  tasks::BatchEnv& envs = *trial_envs_;
  const int N = trials_.trials, L = trials_.length, O = envs.obs_dim(), A = envs.act_dim();
  for (int i = 0; i < N; ++i) {
    const int task = draw_task();  // with replacement or not, as the off-policy agents
    trials_.task[size_t(i)] = task;
    trials_.steps[size_t(i)] = 0;
    envs.env(i).set_task(task_set_.train[size_t(task)]);
    envs.reset_env(i, next_env_seed());
  }
  on_policy_->begin_trials(N);
  std::vector<int> episode(size_t(N), 0), episode_step(size_t(N), 0);
  std::vector<uint8_t> active(size_t(N), 1), end(size_t(N), 0);
  std::vector<float> reward(size_t(N), 0.0f);
  std::vector<double> episode_return(size_t(N), 0.0);
  double return_sum = 0;
  int episodes = 0, running = N;
  while (running > 0) {
    on_policy_->act_trials(envs.obs(), false, rng_act_, trial_act_.data());
    for (int i = 0; i < N; ++i) {
      if (!active[size_t(i)]) continue;
      const int row = i * L + trials_.steps[size_t(i)];
      for (int j = 0; j < O; ++j) trials_.obs(row, j) = envs.obs()[i * O + j];
      for (int j = 0; j < A; ++j) trials_.act(row, j) = trial_act_[size_t(i * A + j)];
    }
    envs.step(trial_act_.data());
    for (int i = 0; i < N; ++i) {
      const size_t k = size_t(i);
      const bool over = envs.terminated()[i] || envs.truncated()[i];
      reward[k] = envs.rewards()[i];
      end[k] = 0;
      if (!active[k]) {  // a finished trial's env idles until every trial is done
        if (over) envs.reset_env(i, 0);
        continue;
      }
      const int row = i * L + trials_.steps[k];
      const bool done = over || episode_step[k] + 1 == max_path_;
      trials_.reward[size_t(row)] = reward[k];
      trials_.episode_end[size_t(row)] = done;
      trials_.episode_step[size_t(row)] = episode_step[k];
      ++trials_.steps[k];
      ++env_steps_;
      ++episode_step[k];
      episode_return[k] += reward[k];
      end[k] = done;
      if (!done) continue;
      return_sum += episode_return[k];
      ++episodes;
      episode_return[k] = 0;
      episode_step[k] = 0;
      if (++episode[k] == config_.episodes_per_trial) {
        active[k] = 0;
        --running;
        envs.reset_env(i, 0);
      } else {  // the next episode of the trial: same task, hidden state carried
        envs.reset_env(i, next_env_seed());
      }
    }
    on_policy_->observe_trials(reward.data(), end.data());
  }
  return return_sum / std::max(1, episodes);
}

void Trainer::on_policy_iteration(Row& metrics, Row& timing) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double train_trial_return = collect_trials();
  const auto t1 = Clock::now();
  TrainStats stats;
  try {
    stats = on_policy_->train_trials(trials_, rng_train_);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("iteration " + std::to_string(iteration_) +
                             ", PPO update: " + e.what() + "; " + stopped_note(config_.run_dir));
  }
  const double train_s = std::chrono::duration<double>(Clock::now() - t1).count();
  const int per_epoch = config_.rl2_minibatch > 0
                            ? (trials_.trials + config_.rl2_minibatch - 1) / config_.rl2_minibatch
                            : 1;
  const int updates = config_.rl2_epochs * per_epoch;
  train_steps_ += updates;
  for (const auto& [k, v] : stats) metrics[k] = v;
  metrics["train_trial_return"] = train_trial_return;  // stochastic, ProMP's AverageReturn
  timing["sample_seconds"] = std::chrono::duration<double>(t1 - t0).count();
  timing["train_seconds"] = train_s;
  timing["updates_per_second"] = updates / std::max(train_s, 1e-9);
}

void Trainer::evaluate_mean_action(Row& metrics, uint64_t seed) {
  const Evaluation e = evaluate(task_set_.test, seed, nullptr, true);
  metrics["test_return_mean_action"] = e.final_return();
  const std::vector<double> by = e.by_trajectory();
  for (size_t k = 0; k < by.size(); ++k)
    metrics["test_return_mean_action_traj" + std::to_string(k)] = by[k];
}

}  // namespace ocean::bench
