#include "tasks/humanoid_tasks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tasks/rewards.h"

namespace ocean::tasks {
namespace {

TEST(Humanoid, DimsCountsAndGoals) {
  const auto dir = make_humanoid_dir_family({});
  EXPECT_EQ(dir->dims().obs_dim, kHumanoidObsDim);
  EXPECT_EQ(dir->dims().act_dim, 17);
  EXPECT_EQ(dir->dims().max_steps, 200);
  EXPECT_EQ(dir->params()["velocity_weight"], 0.25);
  const auto multi = make_humanoid_multi_direc_family({});
  EXPECT_EQ(multi->params()["velocity_weight"], 1.0);
  const TaskSet set = multi->sample_tasks(0);
  EXPECT_EQ(set.train.size(), 15u);
  EXPECT_EQ(set.test.size(), 5u);
  for (const Task& t : set.train) {
    ASSERT_EQ(t.goals.size(), 3u);
    for (const auto& g : t.goals) {
      EXPECT_GE(g[0], 0);
      EXPECT_LT(g[0], 2 * M_PI);
    }
  }
  for (double radius : {0.2, 0.5, 2.0}) {
    const auto goal = make_humanoid_multi_goal_family({{"radius", radius}});
    EXPECT_EQ(goal->goal_dim(), 2);
    for (const Task& t : goal->sample_tasks(1).train) {
      for (const auto& g : t.goals) EXPECT_LE(std::hypot(g[0], g[1]), radius);
    }
  }
}

TEST(Humanoid, ResetObservationLayout) {
  const auto family = make_humanoid_multi_goal_family({});
  auto env = family->make_env(family->sample_tasks(0).train[0]);
  std::vector<float> obs(kHumanoidObsDim);
  env->reset(2, obs.data());
  EXPECT_NEAR(obs[0], 1.4, 0.011);  // torso height with U(+-0.01) noise
  EXPECT_NEAR(obs[1], 1.0, 0.02);   // quaternion w
  for (int i = 5; i < 22; ++i) EXPECT_LE(std::abs(obs[i]), 0.0101) << i;   // hinge angles
  for (int i = 22; i < 45; ++i) EXPECT_LE(std::abs(obs[i]), 0.0101) << i;  // qvel
  double mass = 0;
  for (int b = 0; b < 13; ++b) mass += obs[45 + 10 * b + 9];  // cinert's mass entries
  EXPECT_NEAR(mass, sim::total_mass(sim::humanoid_model()), 1e-3);
  for (int i = 253; i < 270; ++i) EXPECT_EQ(obs[i], 0.0f) << i;  // no actuator torque yet
}

TEST(Humanoid, StepRewardMatchesTheFormula) {
  const auto family = make_humanoid_multi_goal_family({});
  Task task = family->sample_tasks(0).train[0];
  auto env = family->make_env(task);
  std::vector<float> obs(kHumanoidObsDim);
  env->reset(0, obs.data());
  const std::vector<float> action(17, 1.0f);
  const StepResult r = env->step(action.data(), obs.data());
  // Actuator torques are gear * 0.4: every qfrc_actuator entry is 0.4 times a gear (> 0).
  for (int i = 253; i < 270; ++i) EXPECT_GT(obs[i], 0.0f) << i;
  // The reward is at most 5 - the control cost (all distances and impacts cost).
  const std::vector<double> ctrl(17, 0.4);
  EXPECT_LE(r.reward, 5 - humanoid_ctrl_cost(ctrl) + 1e-4);
  EXPECT_FALSE(r.terminated);
}

TEST(Humanoid, FallingTerminates) {
  const auto family = make_humanoid_dir_family({});
  auto env = family->make_env(family->sample_tasks(0).train[0]);
  std::vector<float> obs(kHumanoidObsDim);
  env->reset(0, obs.data());
  const std::vector<float> zero(17, 0.0f);
  int steps = 0;
  StepResult r;
  do {
    r = env->step(zero.data(), obs.data());
    ++steps;
  } while (!r.terminated && !r.truncated);
  EXPECT_TRUE(r.terminated) << steps;
  EXPECT_GT(steps, 10);  // falling 0.4 m from rest takes about 0.29 s, 19 steps
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(obs[0], 1.0f);
}

}  // namespace
}  // namespace ocean::tasks
