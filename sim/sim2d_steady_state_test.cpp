// No allocation in steady state: once warmed up, an env step of the point robot (with an obstacle
// in the way) and of the half-cheetah allocates nothing, Box2D's own allocators included. This
// executable interposes malloc and friends to count every heap allocation.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>

#include "agents/nn/count_allocations.h"
#include "sim/half_cheetah.h"
#include "sim/point_robot.h"

namespace ocean::sim {
namespace {

TEST(Sim2dSteadyState, CheetahStepAllocatesNothing) {
  const CheetahModel model = make_cheetah_model();
  HalfCheetah cheetah(model);
  std::mt19937_64 rng(0);
  std::uniform_real_distribution<double> uniform(-1, 1);
  double ctrl[kCheetahHinges];
  auto run = [&](int steps) {
    for (int t = 0; t < steps; ++t) {
      for (double& u : ctrl) u = uniform(rng);
      cheetah.step(ctrl);
    }
  };
  run(5000);  // Box2D's block allocator grows its pools for contacts while warming up
  const long before = testing::allocations();
  run(5000);
  EXPECT_EQ(testing::allocations() - before, 0);
}

TEST(Sim2dSteadyState, PointRobotStepAllocatesNothing) {
  const PointRobotModel model;
  PointRobot robot(model);
  robot.add_box(0.5, 0, 0.05, 1);
  std::mt19937_64 rng(0);
  std::uniform_real_distribution<double> uniform(-0.2, 0.2);
  auto run = [&](int steps) {
    for (int t = 0; t < steps; ++t) {
      const double a[2] = {uniform(rng), uniform(rng)};
      robot.step(a);
    }
  };
  run(100);
  const long before = testing::allocations();
  run(20000);
  EXPECT_EQ(testing::allocations() - before, 0);
}

}  // namespace
}  // namespace ocean::sim
