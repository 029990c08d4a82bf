// Point-robot navigation (PEARL's point-robot and sparse-point-robot; the paper's Dirichlet
// experiment): the robot starts at (0, 0) and moves by a = 0.1 * action (m) per step towards a goal
// on the unit half-circle. Observation (2): the position (x, y), m. Goal (2): (x, y), m. Single
// stage, 20 steps, 80 train / 20 test tasks by default.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "sim/point_robot.h"
#include "tasks/env.h"
#include "tasks/family.h"

namespace ocean::tasks {

// How a point-robot family places its goals on the unit half-circle.
enum class PointGoals {
  kHalfCircle,  // point-robot: angles linspace(0, pi, train + test), shuffled (PEARL)
  kDirichlet,   // point-robot-dirichlet: angle pi * w, w ~ Beta(alpha, alpha) (the paper)
  kMultiGoal,   // point-robot-multi-goal: `stages` angles U(0, pi), switch steps + jitter
};

// The parameters of a point-robot family.
struct PointRobotConfig {
  PointGoals goals = PointGoals::kHalfCircle;  // goal placement
  bool sparse = false;                         // sparse reward (within goal_radius) or dense
  bool dense_shaping = true;                   // sparse: RL trains on the dense reward (PEARL)
  double goal_radius = 0.2;                    // sparse reward radius, m
  double alpha = 0.2;                          // Beta(alpha, alpha) of the Dirichlet goals
  StageParams stages;                          // multi-goal: goals per task and jitter
  bool left_right = false;                     // multi-goal: goals (+-1, 0) only (any order)
};

// One point robot on one task; observation and reward as in the file comment.
class PointRobotEnv final : public Env {
 public:
  // An env for `task` (goals (x, y)) with the family's reward and time limit.
  PointRobotEnv(Task task, const PointRobotConfig& config, const CommonParams& common);

 private:
  void reset_physics(Rng& rng, float* obs) override;
  Transition advance(const double* action, std::span<const double> goal, float* obs) override;
  void write_obs(float* obs) const;

  PointRobotConfig config_;
  sim::PointRobotModel model_;
  sim::PointRobot robot_;
};

// point-robot: parameters sparse (false), goal_radius (0.2), plus the common ones (80 / 20 tasks,
// 20 steps).
std::unique_ptr<Family> make_point_robot_family(const nlohmann::json& params);

// point-robot-dirichlet: parameters sparse (true), goal_radius (0.2), alpha (0.2), plus the common
// ones (80 / 20 tasks, 20 steps).
std::unique_ptr<Family> make_point_robot_dirichlet_family(const nlohmann::json& params);

std::unique_ptr<Family> make_point_robot_multi_goal_family(const nlohmann::json& params);
// "point-robot-multi-goal": a multi-stage point robot (a small test bed for local inference):
// `stages` goals at angles U(0, pi) on the unit half circle, switching at evenly spaced steps
// +- jitter; dense reward by default; 40 steps, 2 stages, jitter 0. With "left_right": true
// every goal is (1, 0) or (-1, 0), a point-robot analogue of cheetah-multi-direc.

}  // namespace ocean::tasks
