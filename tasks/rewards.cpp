#include "tasks/rewards.h"

#include <algorithm>
#include <cmath>

namespace ocean::tasks {
namespace {

double squared_norm(std::span<const double> v) {
  double sum = 0;
  for (double x : v) sum += x * x;
  return sum;
}

}  // namespace

double point_dense_reward(const double* position, const double* goal) {
  return -std::hypot(position[0] - goal[0], position[1] - goal[1]);
}

double point_sparse_reward(const double* position, const double* goal, double radius) {
  const double d = std::hypot(position[0] - goal[0], position[1] - goal[1]);
  return d <= radius ? 1.0 - d : 0.0;
}

double cheetah_ctrl_cost(std::span<const double> action) {
  return 0.05 * squared_norm(action);
}

double cheetah_dir_reward(double vx, double direction, std::span<const double> action) {
  return direction * vx - cheetah_ctrl_cost(action);
}

double cheetah_vel_reward(double vx, double target, std::span<const double> action) {
  return -std::abs(vx - target) - cheetah_ctrl_cost(action);
}

double humanoid_ctrl_cost(std::span<const double> ctrl) {
  return 0.1 * squared_norm(ctrl);
}

double humanoid_impact_cost(std::span<const double> cfrc_ext) {
  return std::min(5e-7 * squared_norm(cfrc_ext), 10.0);
}

double humanoid_dir_reward(const double* com_displacement, double direction, double weight,
                           double timestep, std::span<const double> ctrl,
                           std::span<const double> cfrc_ext) {
  const double along =
      std::cos(direction) * com_displacement[0] + std::sin(direction) * com_displacement[1];
  return weight * along / timestep - humanoid_ctrl_cost(ctrl) - humanoid_impact_cost(cfrc_ext) +
         kHumanoidAliveBonus;
}

double humanoid_goal_reward(const double* com_xy, const double* goal, std::span<const double> ctrl,
                            std::span<const double> cfrc_ext) {
  const double distance = std::abs(com_xy[0] - goal[0]) + std::abs(com_xy[1] - goal[1]);
  return -distance - humanoid_ctrl_cost(ctrl) - humanoid_impact_cost(cfrc_ext) +
         kHumanoidAliveBonus;
}

}  // namespace ocean::tasks
