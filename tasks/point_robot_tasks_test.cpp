#include "tasks/point_robot_tasks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tasks/rewards.h"

namespace ocean::tasks {
namespace {

TEST(PointRobot, GoalsOnTheUnitHalfCircleWithPearlsCounts) {
  const auto family = make_point_robot_family({});
  EXPECT_EQ(family->dims().obs_dim, 2);
  EXPECT_EQ(family->dims().act_dim, 2);
  EXPECT_EQ(family->dims().max_steps, 20);
  const TaskSet set = family->sample_tasks(0);
  ASSERT_EQ(set.train.size(), 80u);
  ASSERT_EQ(set.test.size(), 20u);
  for (const auto* tasks : {&set.train, &set.test}) {
    for (const Task& t : *tasks) {
      ASSERT_EQ(t.goals.size(), 1u);
      EXPECT_NEAR(std::hypot(t.goals[0][0], t.goals[0][1]), 1, 1e-12);
      EXPECT_GE(t.goals[0][1], -1e-12);
      EXPECT_TRUE(t.switch_steps.empty());
    }
  }
  EXPECT_EQ(nlohmann::json(family->sample_tasks(0)), nlohmann::json(set));
  EXPECT_NE(nlohmann::json(family->sample_tasks(1)), nlohmann::json(set));
}

TEST(PointRobot, DirichletGoalsCrowdAtBothEnds) {
  const auto family =
      make_point_robot_dirichlet_family({{"train_tasks", 800}, {"test_tasks", 200}});
  int ends = 0;
  for (const Task& t : family->sample_tasks(2).train) {
    const double angle = std::atan2(t.goals[0][1], t.goals[0][0]);
    EXPECT_GE(angle, -1e-12);
    EXPECT_LE(angle, std::numbers::pi + 1e-12);
    ends += angle < 0.05 * std::numbers::pi || angle > 0.95 * std::numbers::pi;
  }
  EXPECT_GT(ends, 400);  // P = 0.58 for w ~ Beta(0.2, 0.2)
}

TEST(PointRobot, MovesByATenthOfTheActionAndPaysTheReward) {
  for (bool sparse : {false, true}) {
    const auto family = make_point_robot_family({{"sparse", sparse}});
    const Task task = family->sample_tasks(0).train[0];
    std::unique_ptr<Env> env = family->make_env(task);
    float obs[2];
    env->reset(0, obs);
    EXPECT_EQ(obs[0], 0);
    EXPECT_EQ(obs[1], 0);
    const float action[2] = {1, 0.5f};
    double x = 0, y = 0;
    for (int t = 0; t < 3; ++t) {
      const StepResult r = env->step(action, obs);
      x += 0.1;
      y += 0.05;
      const double s[2] = {x, y};
      const double expected = sparse ? point_sparse_reward(s, task.goals[0].data(), 0.2)
                                     : point_dense_reward(s, task.goals[0].data());
      EXPECT_FLOAT_EQ(r.reward, static_cast<float>(expected));
      EXPECT_FLOAT_EQ(obs[0], static_cast<float>(x));
      EXPECT_FLOAT_EQ(obs[1], static_cast<float>(y));
    }
  }
}

TEST(PointRobot, SparseRewardAtTheGoal) {
  const auto family = make_point_robot_dirichlet_family({});
  Task task = family->sample_tasks(0).train[0];
  task.goals[0] = {0.35, 0.0};
  std::unique_ptr<Env> env = family->make_env(task);
  float obs[2];
  env->reset(0, obs);
  const float right[2] = {1, 0};
  EXPECT_EQ(env->step(right, obs).reward, 0.0f);          // d = 0.25
  EXPECT_NEAR(env->step(right, obs).reward, 0.85, 1e-6);  // d = 0.15
  EXPECT_NEAR(env->step(right, obs).reward, 0.95, 1e-6);  // d = 0.05
}

}  // namespace
}  // namespace ocean::tasks
