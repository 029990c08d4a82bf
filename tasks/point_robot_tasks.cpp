#include "tasks/point_robot_tasks.h"

#include <cmath>
#include <numbers>

#include "tasks/rewards.h"
#include "tasks/sampling.h"

namespace ocean::tasks {
namespace {

constexpr int kObsDim = 2;   // position (x, y)
constexpr int kActDim = 2;   // displacement (x, y) / max_step
constexpr int kGoalDim = 2;  // goal (x, y)

class PointRobotFamily final : public Family {
 public:
  PointRobotFamily(std::string name, const ParamReader& reader, const PointRobotConfig& config,
                   const CommonParams& common)
      : Family(std::move(name), reader, common, {kObsDim, kActDim, common.max_steps}, kGoalDim),
        config_(config) {}

  TaskSet sample_tasks(uint64_t seed) const override {
    Rng rng(seed);
    const int n = common().train_tasks + common().test_tasks;
    if (config_.goals == PointGoals::kMultiGoal) {
      TaskSet set;
      for (int i = 0; i < n; ++i) {
        std::vector<std::vector<double>> goals;
        for (int k = 0; k < config_.stages.stages; ++k) {
          const double a = config_.left_right ? std::numbers::pi * double(rng.below(2))
                                              : std::numbers::pi * rng.uniform();
          goals.push_back({std::cos(a), std::sin(a)});
        }
        Task task = make_task(std::move(goals),
                              sample_switch_steps(rng, config_.stages.stages, common().max_steps,
                                                  config_.stages.jitter));
        (i < common().train_tasks ? set.train : set.test).push_back(std::move(task));
      }
      return set;
    }
    std::vector<double> angles(n);
    if (config_.goals == PointGoals::kHalfCircle) {
      const std::vector<int> order = shuffled_indices(rng, n);
      for (int i = 0; i < n; ++i) {
        angles[i] = n == 1 ? 0.0 : std::numbers::pi * order[i] / (n - 1);
      }
    } else {
      for (double& a : angles)
        a = std::numbers::pi * sample_beta(rng, config_.alpha, config_.alpha);
    }
    TaskSet set;
    for (int i = 0; i < n; ++i) {
      Task task = make_task({{std::cos(angles[i]), std::sin(angles[i])}}, {});
      (i < common().train_tasks ? set.train : set.test).push_back(std::move(task));
    }
    return set;
  }

 private:
  std::unique_ptr<Env> create_env(const Task& task) const override {
    return std::make_unique<PointRobotEnv>(task, config_, common());
  }

  PointRobotConfig config_;
};

std::unique_ptr<Family> make_family(std::string name, const nlohmann::json& params,
                                    PointRobotConfig config) {
  ParamReader reader(name, params);
  config.sparse = reader.boolean("sparse", config.sparse);
  config.dense_shaping = reader.boolean("dense_shaping", config.dense_shaping);
  config.goal_radius = reader.number("goal_radius", config.goal_radius, 0, 10);
  if (config.goals == PointGoals::kDirichlet) {
    config.alpha = reader.number("alpha", config.alpha, 1e-3, 1e3);
  }
  const bool multi = config.goals == PointGoals::kMultiGoal;
  const CommonParams common = read_common(reader, {80, 20, multi ? 40 : 20, true});
  if (multi) {
    config.stages = read_stages(reader, {2, 0.0}, common.max_steps);
    config.left_right = reader.boolean("left_right", false);
  }
  return std::make_unique<PointRobotFamily>(std::move(name), reader, config, common);
}

PointRobotConfig point_config(PointGoals goals, bool sparse) {
  PointRobotConfig c;
  c.goals = goals;
  c.sparse = sparse;
  return c;
}

}  // namespace

PointRobotEnv::PointRobotEnv(Task task, const PointRobotConfig& config, const CommonParams& common)
    : Env({kObsDim, kActDim, common.max_steps}, kGoalDim, std::move(task),
          common.schedule_restarts_each_episode),
      config_(config),
      robot_(model_) {}

void PointRobotEnv::reset_physics(Rng&, float* obs) {
  // PEARL starts every episode at the origin, without noise.
  robot_.reset(model_.start.data());
  write_obs(obs);
}

Transition PointRobotEnv::advance(const double* action, std::span<const double> goal, float* obs) {
  const double move[2] = {model_.max_step * action[0], model_.max_step * action[1]};
  robot_.step(move);
  write_obs(obs);
  const double* position = robot_.position().data();
  const double dense = point_dense_reward(position, goal.data());
  if (!config_.sparse) return {dense, false};
  // Sparse: the task's reward (returns, task inference) is sparse; with dense_shaping the RL
  // learner trains on the dense distance, as PEARL's sparse point robot does.
  const double sparse = point_sparse_reward(position, goal.data(), config_.goal_radius);
  return {sparse, false, config_.dense_shaping ? dense : sparse};
}

void PointRobotEnv::write_obs(float* obs) const {
  obs[0] = static_cast<float>(robot_.position()[0]);
  obs[1] = static_cast<float>(robot_.position()[1]);
}

std::unique_ptr<Family> make_point_robot_family(const nlohmann::json& params) {
  return make_family("point-robot", params, point_config(PointGoals::kHalfCircle, false));
}

std::unique_ptr<Family> make_point_robot_dirichlet_family(const nlohmann::json& params) {
  return make_family("point-robot-dirichlet", params, point_config(PointGoals::kDirichlet, true));
}

std::unique_ptr<Family> make_point_robot_multi_goal_family(const nlohmann::json& params) {
  return make_family("point-robot-multi-goal", params, point_config(PointGoals::kMultiGoal, false));
}

}  // namespace ocean::tasks
