// Every task's reward as a pure function of physics readouts (REFERENCE.md section 6, which reads
// them from PEARL's and OCEAN's code and gym's MuJoCo environments), so each can be tested on
// hand-set numbers.
#pragma once

#include <span>

namespace ocean::tasks {

// Point robot, dense (PEARL's point-robot): r = -|s - g| (Euclidean) for position s (2) and goal
// g (2), m.
double point_dense_reward(const double* position, const double* goal);

// Point robot, sparse (PEARL's sparse-point-robot): r = 1 - d if d = |s - g| <= radius, else 0.
double point_sparse_reward(const double* position, const double* goal, double radius);

// The cheetah's control cost 0.05 |a|^2 (PEARL: 0.5 * 0.1 * sum a^2) for action a in [-1, 1].
double cheetah_ctrl_cost(std::span<const double> action);

// cheetah-dir, cheetah-fwd-back, cheetah-multi-direc: r = direction * vx - 0.05 |a|^2, vx the
// forward velocity of the root (m/s), direction +-1.
double cheetah_dir_reward(double vx, double direction, std::span<const double> action);

// cheetah-vel, cheetah-multi-vel: r = -|vx - target| - 0.05 |a|^2, velocities in m/s.
double cheetah_vel_reward(double vx, double target, std::span<const double> action);

// The humanoid's control cost 0.1 |ctrl|^2 for ctrl (17) in [-0.4, 0.4] (gym, PEARL).
double humanoid_ctrl_cost(std::span<const double> ctrl);

// The humanoid's impact cost min(5e-7 |cfrc_ext|^2, 10) over the contact wrenches (13 x 6).
double humanoid_impact_cost(std::span<const double> cfrc_ext);

// The humanoid's alive bonus (gym, PEARL, OCEAN).
inline constexpr double kHumanoidAliveBonus = 5.0;

// humanoid-dir (weight 0.25, PEARL) and humanoid-multi-direc (weight 1, OCEAN):
// r = weight * (cos th, sin th) . d / timestep - 0.1 |ctrl|^2 - impact + 5, with d (2) the
// displacement of the centre of mass over the env step (m) and th the goal direction (rad). As
// PEARL's code does, d is divided by the physics timestep (0.003 s), not by the env step's
// duration (0.015 s): the velocity term is 5 * weight times the true centre-of-mass velocity.
double humanoid_dir_reward(const double* com_displacement, double direction, double weight,
                           double timestep, std::span<const double> ctrl,
                           std::span<const double> cfrc_ext);

// humanoid-multi-goal (OCEAN): r = -|c - g|_1 - 0.1 |ctrl|^2 - impact + 5 for the centre of mass
// c (2, x y after the step) and the goal g (2), m.
double humanoid_goal_reward(const double* com_xy, const double* goal, std::span<const double> ctrl,
                            std::span<const double> cfrc_ext);

}  // namespace ocean::tasks
