// The point robot on Box2D: a small disc in the plane moved by clipped displacements, as in PEARL's
// point-robot navigation, with optional obstacles that block it.
//
// Exactness. The state is kept in double and, when nothing is in the way, one step is exactly
// s' = s + clip(a, -max_step, max_step) per coordinate (the same double operations). Box2D only
// answers whether an obstacle is in the way: the move is swept against the world's fixtures with
// Box2D's shape cast; if the sweep hits, the robot stops just short of the contact and slides
// along the obstacle with what is left of the move. The robot's Box2D body (kinematic) follows the
// double state rounded to float, so tasks may query it (overlaps with goal sensors).
#pragma once

#include <array>
#include <memory>
#include <nlohmann/json.hpp>

class b2World;
class b2Body;

namespace ocean::sim {

// The fixed description of the point robot.
struct PointRobotModel {
  double max_step = 0.1;                  // each coordinate of a move is clipped to +-max_step, m
  double radius = 0.02;                   // radius of the robot's disc against obstacles, m
  std::array<double, 2> start{0.0, 0.0};  // start position (x, y), m
  int max_slides = 2;                     // slides along obstacles within one step
};

// The model as JSON: max step, radius, start, slides.
nlohmann::json describe(const PointRobotModel& model);

// One simulated point robot: owns a Box2D world holding its body and any obstacles; `model` must
// outlive it.
class PointRobot {
 public:
  // Places the robot at the model's start in a world without obstacles.
  explicit PointRobot(const PointRobotModel& model);
  ~PointRobot();
  PointRobot(const PointRobot&) = delete;
  PointRobot& operator=(const PointRobot&) = delete;

  // Moves the robot to position (2) (obstacles stay); the caller adds any reset noise.
  void reset(const double* position);

  // One step by the displacement action (2), clipped per coordinate; allocates nothing.
  void step(const double* action);

  // The position (x, y), m.
  const std::array<double, 2>& position() const { return position_; }

  // Adds a static axis-aligned box obstacle centred at (x, y) with half extents (hx, hy), m.
  b2Body* add_box(double x, double y, double hx, double hy);

  // The Box2D world, for tasks that add obstacles of other shapes (non-sensor fixtures block).
  b2World& world() { return *world_; }

  // The fixed description this robot simulates.
  const PointRobotModel& model() const { return *model_; }

 private:
  // Puts the robot's Box2D body at the (float-rounded) position.
  void place_body();

  const PointRobotModel* model_;
  std::unique_ptr<b2World> world_;
  b2Body* body_ = nullptr;
  std::array<double, 2> position_{};
};

}  // namespace ocean::sim
