#include "sim/half_cheetah.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

namespace ocean::sim {
namespace {

// MuJoCo 2.2.2's figures for gym's half_cheetah.xml (mj_getTotalmass, body_mass, and body_inertia
// turned back to the body frame by body_iquat, its y entry), in the order of CheetahModel::links.
constexpr double kMuJoCoMass[kCheetahLinks] = {6.25, 1.54, 1.59, 1.10, 1.44, 1.20, 0.88};
constexpr double kMuJoCoInertia[kCheetahLinks] = {0.89711769, 0.01684434, 0.01826742, 0.00635242,
                                                  0.01373964, 0.00822211, 0.00352911};
constexpr double kMuJoCoRestHeight = 0.568;  // torso frame z after 5 s of zero control, m

// Capsules of gym's model: radius 0.046 and the full length of each axis (2 x half-length).
double capsule_mass(double length) {
  const double r = 0.046;
  return 1000 * std::numbers::pi * r * r * (length + 4 * r / 3);
}

TEST(HalfCheetah, MassesMatchGymModel) {
  const CheetahModel model = make_cheetah_model();
  // pi r^2 (L + 4r/3) at density 1000, each link from gym's geom sizes, scaled to 14 kg in total.
  const double unscaled[kCheetahLinks] = {capsule_mass(1.0) + capsule_mass(0.3),
                                          capsule_mass(0.29),
                                          capsule_mass(0.3),
                                          capsule_mass(0.188),
                                          capsule_mass(0.266),
                                          capsule_mass(0.212),
                                          capsule_mass(0.14)};
  double sum = 0;
  for (double m : unscaled) sum += m;
  EXPECT_NEAR(total_mass(model), 14.0, 1e-9);
  for (int i = 0; i < kCheetahLinks; ++i) {
    const double mass = model.links[i].mass;
    EXPECT_NEAR(mass, unscaled[i] * 14 / sum, 0.01 * mass) << model.links[i].name;
    EXPECT_NEAR(mass, kMuJoCoMass[i], 0.01 * kMuJoCoMass[i]) << model.links[i].name;
    EXPECT_NEAR(model.links[i].inertia, kMuJoCoInertia[i], 0.01 * kMuJoCoInertia[i])
        << model.links[i].name;
  }
}

TEST(HalfCheetah, SignsFollowMuJoCo) {
  const CheetahModel model = make_cheetah_model();
  HalfCheetah cheetah(model);
  double com_level[2], com_pitched[2];
  cheetah.get_torso_com(com_level);
  // rooty > 0 turns +x towards -z: the torso's centre of mass (forward of the origin) drops.
  std::array<double, kCheetahDof> qpos{}, qvel{};
  qpos[2] = 0.1;
  cheetah.reset(qpos.data(), qvel.data());
  cheetah.get_torso_com(com_pitched);
  EXPECT_GT(com_level[0], 0);
  EXPECT_LT(com_pitched[1], com_level[1]);
  // A positive control drives its hinge towards positive angles.
  cheetah.reset(cheetah_init_qpos().data(), qvel.data());
  const double ctrl[kCheetahHinges] = {1, 1, 1, 1, 1, 1};
  cheetah.step(ctrl);
  cheetah.get_qvel(qvel.data());
  for (int j = 0; j < kCheetahHinges; ++j) EXPECT_GT(qvel[3 + j], 0) << j;
}

TEST(HalfCheetah, ResetRoundTrips) {
  const CheetahModel model = make_cheetah_model();
  HalfCheetah cheetah(model);
  const std::array<double, kCheetahDof> qpos = {0.3, -0.1, 0.2, 0.1, -0.2, 0.3, -0.4, 0.5, -0.1};
  const std::array<double, kCheetahDof> qvel = {1, -0.5, 2, -1, 3, -2, 1, 0.5, -3};
  cheetah.reset(qpos.data(), qvel.data());
  std::array<double, kCheetahDof> q{}, v{};
  cheetah.get_qpos(q.data());
  cheetah.get_qvel(v.data());
  for (int i = 0; i < kCheetahDof; ++i) {
    EXPECT_NEAR(q[i], qpos[i], 1e-5) << i;
    EXPECT_NEAR(v[i], qvel[i], 1e-4) << i;
  }
}

TEST(HalfCheetah, RestsAtMuJoCoHeightWithoutPenetration) {
  const CheetahModel model = make_cheetah_model();
  HalfCheetah cheetah(model);
  const double ctrl[kCheetahHinges] = {};
  std::array<double, kCheetahDof> qpos{}, qvel{};
  const int steps = static_cast<int>(std::lround(5.0 / (model.timestep * model.frame_skip)));
  for (int t = 0; t < steps; ++t) {
    cheetah.step(ctrl);
    // Box2D keeps resting contacts within b2_linearSlop (5 mm); allow twice that.
    ASSERT_GT(cheetah.min_clearance(), -0.01) << "step " << t;
  }
  cheetah.get_qpos(qpos.data());
  cheetah.get_qvel(qvel.data());
  const double height = model.links[0].pos[1] + qpos[1];
  std::printf("torso height at rest: %.4f m (MuJoCo 2.2.2: %.3f m)\n", height, kMuJoCoRestHeight);
  EXPECT_NEAR(height, kMuJoCoRestHeight, 0.1 * kMuJoCoRestHeight);
  for (double v : qvel) EXPECT_LT(std::abs(v), 0.05);
}

TEST(HalfCheetah, RandomActionsStayFiniteAndWithinRanges) {
  const CheetahModel model = make_cheetah_model();
  HalfCheetah cheetah(model);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uniform(-1, 1);
  // Box2D's revolute limits are hard constraints solved to b2_angularSlop (2 degrees); under full
  // random torques a hinge overshoots by a few hundredths of a radian (0.036 measured).
  constexpr double kRangeTolerance = 0.08;  // rad
  // Impacts push a link into the ground within one step before contacts push it out (0.036 m
  // measured); MuJoCo 2.2.2 on gym's model reaches 0.045 m under the same kind of actions.
  constexpr double kPenetrationTolerance = 0.05;  // m
  double worst = 0, deepest = 0;
  std::array<double, kCheetahDof> qpos{}, qvel{};
  double ctrl[kCheetahHinges];
  for (int t = 0; t < 100000; ++t) {
    for (double& u : ctrl) u = uniform(rng);
    cheetah.step(ctrl);
    cheetah.get_qpos(qpos.data());
    cheetah.get_qvel(qvel.data());
    for (int i = 0; i < kCheetahDof; ++i) {
      ASSERT_TRUE(std::isfinite(qpos[i]) && std::isfinite(qvel[i])) << "step " << t;
    }
    for (int j = 0; j < kCheetahHinges; ++j) {
      const auto& range = model.links[j + 1].range;
      worst = std::max({worst, range[0] - qpos[3 + j], qpos[3 + j] - range[1]});
    }
    deepest = std::max(deepest, -cheetah.min_clearance());
  }
  std::printf("largest hinge range violation: %.4f rad, deepest penetration %.4f m\n", worst,
              deepest);
  EXPECT_LT(worst, kRangeTolerance);
  EXPECT_LT(deepest, kPenetrationTolerance);
}

TEST(HalfCheetah, SameActionsGiveBitIdenticalStates) {
  const CheetahModel model = make_cheetah_model();
  auto run = [&](HalfCheetah& cheetah) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> uniform(-1, 1);
    double ctrl[kCheetahHinges];
    for (int t = 0; t < 1000; ++t) {
      for (double& u : ctrl) u = uniform(rng);
      cheetah.step(ctrl);
    }
    std::vector<double> state(2 * kCheetahDof);
    cheetah.get_qpos(state.data());
    cheetah.get_qvel(state.data() + kCheetahDof);
    return state;
  };
  HalfCheetah first(model), second(model);
  const std::vector<double> a = run(first), b = run(second);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  // A reset forgets the past: rerunning the first cheetah after a reset repeats the trajectory.
  const std::array<double, kCheetahDof> zero{};
  first.reset(cheetah_init_qpos().data(), zero.data());
  const std::vector<double> c = run(first);
  EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(HalfCheetah, DescribesItselfAsJson) {
  const CheetahModel model = make_cheetah_model();
  const nlohmann::json j = describe(model);
  EXPECT_EQ(j["robot"], "half-cheetah");
  EXPECT_DOUBLE_EQ(j["timestep"].get<double>(), 0.01);
  EXPECT_EQ(j["frame_skip"], 5);
  EXPECT_DOUBLE_EQ(j["friction"].get<double>(), 0.4);
  EXPECT_NEAR(j["total_mass"].get<double>(), 14, 1e-9);
  ASSERT_EQ(j["links"].size(), 7u);
  EXPECT_EQ(j["links"][0]["name"], "torso");
  EXPECT_EQ(j["links"][0]["geoms"].size(), 2u);
  const double gears[kCheetahHinges] = {120, 90, 60, 120, 60, 30};
  for (int j_index = 0; j_index < kCheetahHinges; ++j_index) {
    const nlohmann::json& joint = j["links"][j_index + 1]["joint"];
    EXPECT_DOUBLE_EQ(joint["gear"].get<double>(), gears[j_index]);
    EXPECT_DOUBLE_EQ(joint["armature"].get<double>(), 0.1);
  }
  EXPECT_EQ(j["links"][3]["parent"], "bshin");
  EXPECT_DOUBLE_EQ(j["links"][1]["joint"]["range"][1].get<double>(), 1.05);
  EXPECT_DOUBLE_EQ(j["links"][1]["joint"]["stiffness"].get<double>(), 240);
  EXPECT_DOUBLE_EQ(j["links"][1]["joint"]["damping"].get<double>(), 6);
  EXPECT_EQ(j["qpos"].size(), 9u);
}

}  // namespace
}  // namespace ocean::sim
