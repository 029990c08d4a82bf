#include "tasks/rewards.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace ocean::tasks {
namespace {

TEST(Rewards, PointRobotDenseIsMinusTheDistance) {
  const double s[2] = {0.3, 0.4}, g[2] = {0, 0};
  EXPECT_DOUBLE_EQ(point_dense_reward(s, g), -0.5);
}

TEST(Rewards, PointRobotSparsePaysOneMinusDistanceInsideTheRadius) {
  const double g[2] = {1, 0};
  const double inside[2] = {0.9, 0}, edge[2] = {0.8, 0}, outside[2] = {0.7, 0};
  EXPECT_NEAR(point_sparse_reward(inside, g, 0.2), 0.9, 1e-12);
  EXPECT_NEAR(point_sparse_reward(edge, g, 0.2 + 1e-12), 0.8, 1e-12);
  EXPECT_EQ(point_sparse_reward(outside, g, 0.2), 0.0);
}

TEST(Rewards, CheetahDirection) {
  const std::vector<double> a = {1, -1, 0, 0, 0, 0};  // |a|^2 = 2: cost 0.1
  EXPECT_NEAR(cheetah_dir_reward(2.0, 1, a), 1.9, 1e-12);
  EXPECT_NEAR(cheetah_dir_reward(2.0, -1, a), -2.1, 1e-12);
  EXPECT_NEAR(cheetah_ctrl_cost(a), 0.1, 1e-12);
}

TEST(Rewards, CheetahVelocity) {
  const std::vector<double> zero(6, 0.0), a(6, 0.5);  // |a|^2 = 1.5: cost 0.075
  EXPECT_DOUBLE_EQ(cheetah_vel_reward(2.0, 1.5, zero), -0.5);
  EXPECT_DOUBLE_EQ(cheetah_vel_reward(1.0, 1.5, zero), -0.5);
  EXPECT_NEAR(cheetah_vel_reward(1.5, 1.5, a), -0.075, 1e-12);
}

TEST(Rewards, HumanoidCosts) {
  const std::vector<double> ctrl(17, 0.4);  // |ctrl|^2 = 2.72: cost 0.272
  EXPECT_NEAR(humanoid_ctrl_cost(ctrl), 0.272, 1e-12);
  std::vector<double> cfrc(78, 0.0);
  cfrc[5] = 1000;  // |cfrc|^2 = 1e6: cost 0.5
  EXPECT_NEAR(humanoid_impact_cost(cfrc), 0.5, 1e-12);
  cfrc[11] = 1e5;  // capped at 10
  EXPECT_DOUBLE_EQ(humanoid_impact_cost(cfrc), 10.0);
}

TEST(Rewards, HumanoidDirectionDividesByThePhysicsTimestep) {
  const std::vector<double> ctrl(17, 0.0), cfrc(78, 0.0);
  // The centre of mass moves 0.015 m along +y in one env step (1 m/s): PEARL's term is
  // 0.25 * 0.015 / 0.003 = 1.25.
  const double d[2] = {0, 0.015};
  EXPECT_NEAR(humanoid_dir_reward(d, std::numbers::pi / 2, 0.25, 0.003, ctrl, cfrc), 6.25, 1e-9);
  EXPECT_NEAR(humanoid_dir_reward(d, -std::numbers::pi / 2, 1.0, 0.003, ctrl, cfrc), 0.0, 1e-9);
  EXPECT_NEAR(humanoid_dir_reward(d, 0, 1.0, 0.003, ctrl, cfrc), 5.0, 1e-9);
}

TEST(Rewards, HumanoidGoalUsesTheL1Distance) {
  const std::vector<double> ctrl(17, 0.1), cfrc(78, 0.0);  // ctrl cost 0.017
  const double com[2] = {1, 1}, goal[2] = {0.5, -1};
  EXPECT_NEAR(humanoid_goal_reward(com, goal, ctrl, cfrc), -2.5 - 0.017 + 5, 1e-12);
}

}  // namespace
}  // namespace ocean::tasks
