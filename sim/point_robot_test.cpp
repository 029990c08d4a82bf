#include "sim/point_robot.h"

#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace ocean::sim {
namespace {

TEST(PointRobot, OpenPlaneStepIsExactlyClippedDisplacement) {
  const PointRobotModel model;
  PointRobot robot(model);
  EXPECT_EQ(robot.position()[0], 0.0);
  EXPECT_EQ(robot.position()[1], 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-0.3, 0.3);
  double s[2] = {0, 0};  // the reference formula, in double
  for (int t = 0; t < 100000; ++t) {
    const double a[2] = {uniform(rng), uniform(rng)};
    robot.step(a);
    for (int i = 0; i < 2; ++i) s[i] = s[i] + std::clamp(a[i], -0.1, 0.1);
    ASSERT_EQ(robot.position()[0], s[0]) << "step " << t;  // bitwise equal
    ASSERT_EQ(robot.position()[1], s[1]) << "step " << t;
  }
}

TEST(PointRobot, WallBlocksAndRobotSlidesAlongIt) {
  const PointRobotModel model;
  PointRobot robot(model);
  robot.add_box(0.5, 0, 0.05, 1);  // a wall whose face is at x = 0.45
  const double a[2] = {0.1, 0.05};
  for (int t = 0; t < 20; ++t) {
    robot.step(a);
    ASSERT_LT(robot.position()[0] + model.radius, 0.45) << "step " << t;
  }
  // It rests against the face (within Box2D's skin and slop) and keeps sliding up along it.
  EXPECT_GT(robot.position()[0] + model.radius, 0.45 - 0.03);
  EXPECT_NEAR(robot.position()[1], 20 * 0.05, 1e-3);
}

TEST(PointRobot, ResetAndSensorsDoNotBlock) {
  const PointRobotModel model;
  PointRobot robot(model);
  b2BodyDef def;
  b2Body* goal = robot.world().CreateBody(&def);
  b2CircleShape disc;
  disc.m_p.Set(0.3f, 0);
  disc.m_radius = 0.2f;
  b2FixtureDef fixture;
  fixture.shape = &disc;
  fixture.isSensor = true;
  goal->CreateFixture(&fixture);
  const double start[2] = {-0.25, 0};
  robot.reset(start);
  const double a[2] = {0.1, 0};
  for (int t = 0; t < 10; ++t) robot.step(a);
  EXPECT_NEAR(robot.position()[0], 0.75, 1e-12);
}

TEST(PointRobot, DescribesItselfAsJson) {
  const nlohmann::json j = describe(PointRobotModel{});
  EXPECT_EQ(j["robot"], "point-robot");
  EXPECT_DOUBLE_EQ(j["max_step"].get<double>(), 0.1);
  EXPECT_EQ(j["start"], nlohmann::json({0.0, 0.0}));
}

}  // namespace
}  // namespace ocean::sim
