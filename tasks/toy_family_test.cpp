// The walk-through of docs/adding_a_task.md, built the same way: a toy family "line-goals" (a
// point on a line that must reach one target, then another) made of a reward function, an Env, a
// Family and a registry entry, then checked the way every built-in family is.
#include <gtest/gtest.h>

#include <cmath>

#include "tasks/check_env.h"
#include "tasks/family.h"
#include "tasks/registry.h"
#include "tasks/sampling.h"

namespace ocean::tasks {
namespace {

// Step 1: the reward, a pure function of readouts: r = -|x - g| for position x and target g (m).
double line_reward(double x, double target) {
  return -std::abs(x - target);
}

// Step 2: the env. Observation (1): the position, m. Action (1): velocity, 0.2 m per step per unit.
// Goal (1): a target position, m.
class LineEnv final : public Env {
 public:
  LineEnv(Task task, const CommonParams& common)
      : Env({1, 1, common.max_steps}, 1, std::move(task), common.schedule_restarts_each_episode) {}

 private:
  void reset_physics(Rng& rng, float* obs) override {
    x_ = rng.uniform(-0.1, 0.1);  // reset noise comes from the env's Rng
    obs[0] = static_cast<float>(x_);
  }
  Transition advance(const double* action, std::span<const double> goal, float* obs) override {
    x_ += 0.2 * action[0];
    obs[0] = static_cast<float>(x_);
    return {line_reward(x_, goal[0]), false};
  }
  double x_ = 0;
};

// Step 3: the family. Parameters: "span" (targets U(-span, span), default 1) and the common and
// stage parameters (2 stages switching at max_steps / 2 + U(+-10)).
class LineFamily final : public Family {
 public:
  LineFamily(const ParamReader& reader, double span, const CommonParams& common,
             const StageParams& stages)
      : Family("line-goals", reader, common, {1, 1, common.max_steps}, 1),
        span_(span),
        stages_(stages) {}

  TaskSet sample_tasks(uint64_t seed) const override {
    Rng rng(seed);
    TaskSet set;
    for (int i = 0; i < common().train_tasks + common().test_tasks; ++i) {
      std::vector<std::vector<double>> goals;
      for (int k = 0; k < stages_.stages; ++k) goals.push_back({rng.uniform(-span_, span_)});
      std::vector<int> switches =
          sample_switch_steps(rng, stages_.stages, common().max_steps, stages_.jitter);
      (i < common().train_tasks ? set.train : set.test)
          .push_back(make_task(std::move(goals), std::move(switches)));
    }
    return set;
  }

 private:
  std::unique_ptr<Env> create_env(const Task& task) const override {
    return std::make_unique<LineEnv>(task, common());
  }
  double span_;
  StageParams stages_;
};

// Step 4: the factory the registry calls, reading every parameter (unknown keys are errors).
std::unique_ptr<Family> make_line_goals_family(const nlohmann::json& params) {
  ParamReader reader("line-goals", params);
  const double span = reader.number("span", 1.0, 0, 100);
  const CommonParams common = read_common(reader, {20, 5, 50, true});
  const StageParams stages = read_stages(reader, {2, 10}, common.max_steps);
  return std::make_unique<LineFamily>(reader, span, common, stages);
}

// Step 5: register it (a built-in family is a line in builtin_families() in tasks/registry.cpp).
class ToyFamily : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    register_family(
        {"line-goals", "toy: reach one target on a line, then another", make_line_goals_family});
  }
};

// Step 6: the tests every family gets.
TEST_F(ToyFamily, RewardOnHandSetNumbers) {
  EXPECT_DOUBLE_EQ(line_reward(0.5, 1.0), -0.5);
  EXPECT_DOUBLE_EQ(line_reward(-1.0, 1.0), -2.0);
}

TEST_F(ToyFamily, IsListedAndPassesTheEnvChecker) {
  const std::vector<std::string> names = family_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "line-goals"), names.end());
  const auto family = make_family("line-goals", {{"span", 2.0}});
  const TaskSet set = family->sample_tasks(0);
  EXPECT_EQ(set.train.size(), 20u);
  EXPECT_EQ(set.test.size(), 5u);
  check_env(*family, set.train[0]);
  EXPECT_EQ(nlohmann::json(family->sample_tasks(0)), nlohmann::json(set));
  EXPECT_THROW(make_family("line-goals", {{"spam", 2.0}}), std::invalid_argument);
  EXPECT_THROW(register_family({"line-goals", "again", make_line_goals_family}),
               std::invalid_argument);
}

TEST_F(ToyFamily, ScheduleSwitchesTheTarget) {
  const auto family = make_family("line-goals");
  const Task task = family->sample_tasks(1).train[0];
  auto env = make_env(task);  // from the task alone, as a results file would be re-read
  float obs[1];
  env->reset(0, obs);
  const float still = 0;
  for (int t = 0; t < 50; ++t) {
    env->step(&still, obs);
    EXPECT_EQ(env->info().goal[0], task.goals[t < task.switch_steps[0] ? 0 : 1][0]) << t;
  }
}

}  // namespace
}  // namespace ocean::tasks
