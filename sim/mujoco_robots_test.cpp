#include "sim/mujoco_robots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace ocean::sim {
namespace {

constexpr double kGymRestHeight = 0.568;  // MuJoCo 2.2.2, gym's half_cheetah.xml: torso z after
                                          // 5 s of zero control, m (sim/half_cheetah_test.cpp)

const MjCheetahModel& cheetah() {
  static const CheetahModel robot = make_cheetah_model();
  static const MjCheetahModel model(robot);
  return model;
}

const MjHumanoidModel& humanoid() {
  static const MjHumanoidModel model(humanoid_model());
  return model;
}

// `steps` env steps of uniform ctrl in [-limit, limit] from `seed`; the qpos and qvel after each.
template <typename Sim>
std::vector<double> trajectory(Sim& sim, int dof_q, int dof_v, int act, double limit, int steps,
                               unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-limit, limit);
  std::vector<double> ctrl(act), out, q(dof_q), v(dof_v);
  for (int t = 0; t < steps; ++t) {
    for (double& u : ctrl) u = uniform(rng);
    sim.step(ctrl.data());
    sim.get_qpos(q.data());
    sim.get_qvel(v.data());
    out.insert(out.end(), q.begin(), q.end());
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

TEST(MjCheetah, RestsAtGymsHeight) {
  MjCheetah sim(cheetah());
  const double zero[kCheetahHinges] = {};
  for (int t = 0; t < 100; ++t) sim.step(zero);  // 100 env steps of 0.05 s
  double qpos[kCheetahDof];
  sim.get_qpos(qpos);
  const double height = cheetah().robot->links[0].pos[1] + qpos[1];
  std::printf("MuJoCo cheetah at rest: torso z %.4f m (gym's model: %.3f m)\n", height,
              kGymRestHeight);
  EXPECT_NEAR(height, kGymRestHeight, 0.005);
  EXPECT_NEAR(qpos[2], 0, 0.2);  // still upright
}

TEST(MjCheetah, SameActionsGiveBitIdenticalStatesWhateverCameBefore) {
  const std::array<double, kCheetahDof> qpos = cheetah_init_qpos();
  std::array<double, kCheetahDof> qvel{};
  qvel[0] = 0.3;
  MjCheetah a(cheetah()), b(cheetah());
  a.reset(qpos.data(), qvel.data());
  const std::vector<double> first = trajectory(a, 9, 9, 6, 1.0, 300, 5);
  trajectory(b, 9, 9, 6, 1.0, 123, 9);  // another history first
  b.reset(qpos.data(), qvel.data());
  EXPECT_EQ(trajectory(b, 9, 9, 6, 1.0, 300, 5), first);
  a.reset(qpos.data(), qvel.data());
  EXPECT_NE(trajectory(a, 9, 9, 6, 1.0, 300, 6), first);  // other actions, another trajectory
}

TEST(MjCheetah, ClipsCtrlAndStaysInTheWorld) {
  MjCheetah a(cheetah()), b(cheetah());
  const double big[kCheetahHinges] = {5, -5, 5, -5, 5, -5};
  const double clipped[kCheetahHinges] = {1, -1, 1, -1, 1, -1};
  double qa[kCheetahDof], qb[kCheetahDof];
  for (int t = 0; t < 20; ++t) {
    a.step(big);
    b.step(clipped);
  }
  a.get_qpos(qa);
  b.get_qpos(qb);
  for (int i = 0; i < kCheetahDof; ++i) EXPECT_EQ(qa[i], qb[i]) << i;
  // 2,000 random steps: soft contacts sink a link a few cm at most (gym's model: 0.045 m).
  double deepest = 0;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uniform(-1, 1);
  double ctrl[kCheetahHinges];
  for (int t = 0; t < 2000; ++t) {
    for (double& u : ctrl) u = uniform(rng);
    a.step(ctrl);
    deepest = std::max(deepest, -a.min_clearance());
  }
  EXPECT_LT(deepest, 0.08);
  EXPECT_GT(deepest, 0.0);  // contacts are soft: some penetration happens
}

TEST(MjCheetah, TorsoComIsTheTorsosCentreOfMassAsOnBox2D) {
  const CheetahModel& robot = *cheetah().robot;
  std::array<double, kCheetahDof> qpos{}, qvel{};
  qpos[0] = 0.4;
  qpos[1] = 0.3;
  qpos[2] = 0.5;  // pitched
  MjCheetah mj(cheetah());
  HalfCheetah box(robot);
  mj.reset(qpos.data(), qvel.data());
  box.reset(qpos.data(), qvel.data());
  double a[2], b[2];
  mj.get_torso_com(a);
  box.get_torso_com(b);
  EXPECT_NEAR(a[0], b[0], 1e-6);  // Box2D stores floats
  EXPECT_NEAR(a[1], b[1], 1e-6);
  EXPECT_GT(std::abs(a[0] - (robot.links[0].pos[0] + qpos[0])), 1e-3);  // not the frame origin
}

TEST(MjCheetah, ADivergedStateThrowsInsteadOfMuJoCosSilentReset) {
  MjCheetah sim(cheetah());
  std::array<double, kCheetahDof> qpos = cheetah_init_qpos(), qvel{};
  const double zero[kCheetahHinges] = {};
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), 1e11}) {
    qvel[4] = bad;
    sim.reset(qpos.data(), qvel.data());
    EXPECT_THROW(sim.step(zero), std::runtime_error);
    EXPECT_THROW(sim.step(zero), std::runtime_error);  // until a reset
  }
  qvel[4] = 0;
  sim.reset(qpos.data(), qvel.data());
  EXPECT_NO_THROW(sim.step(zero));
  double q[kCheetahDof];
  sim.get_qpos(q);
  for (double x : q) EXPECT_TRUE(std::isfinite(x));
}

TEST(MjHumanoid, ReadoutsInTheSimsLayout) {
  const HumanoidModel& robot = humanoid_model();
  MjHumanoid sim(humanoid());
  std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(robot);
  std::array<double, kHumanoidQvel> qvel{};
  qpos[3] = 2;  // an unnormalised quaternion: normalised on reset
  for (int j = 0; j < kHumanoidJoints; ++j) {
    qpos[7 + j] = 0.01 * (j + 1);
    qvel[6 + j] = -0.02 * (j + 1);
  }
  sim.reset(qpos.data(), qvel.data());
  std::array<double, kHumanoidQpos> q;
  std::array<double, kHumanoidQvel> v;
  sim.get_qpos(q.data());
  sim.get_qvel(v.data());
  EXPECT_DOUBLE_EQ(q[3], 1);
  for (int j = 0; j < kHumanoidJoints; ++j) {
    EXPECT_DOUBLE_EQ(q[7 + j], qpos[7 + j]) << robot.joints[j].name;  // actuator order kept
    EXPECT_DOUBLE_EQ(v[6 + j], qvel[6 + j]) << robot.joints[j].name;
  }
  std::array<double, 10 * kHumanoidBodies> cinert;
  sim.get_body_inertias(cinert.data());
  double mass = 0;
  for (int b = 0; b < kHumanoidBodies; ++b) mass += cinert[10 * b + 9];
  EXPECT_NEAR(mass, total_mass(robot), 1e-9);

  // Full ctrl: the actuator torques are gear * 0.4 in actuator order.
  const std::vector<double> ctrl(kHumanoidJoints, 3.0);  // clipped to 0.4
  sim.step(ctrl.data());
  std::array<double, kHumanoidJoints> tau;
  sim.get_actuator_forces(tau.data());
  for (int j = 0; j < kHumanoidJoints; ++j) {
    EXPECT_NEAR(tau[j], robot.joints[j].gear * robot.ctrl_limit, 1e-9) << robot.joints[j].name;
  }
}

// With the robot on the floor, cfrc_ext is not zero (gym on MuJoCo 2.x would give zeros), its
// vertical forces carry about the robot's weight, and a falling robot's centre of mass moves down.
TEST(MjHumanoid, ContactForcesOnceFallen) {
  const HumanoidModel& robot = humanoid_model();
  MjHumanoid sim(humanoid());
  const std::vector<double> zero(kHumanoidJoints, 0.0);
  double com0[3], vel[3];
  sim.get_com(com0, vel);
  for (int t = 0; t < 400; ++t) sim.step(zero.data());  // 6 s: fallen and at rest
  double com[3];
  sim.get_com(com, vel);
  EXPECT_LT(com[2], com0[2] - 0.5);
  for (double x : vel) EXPECT_LT(std::abs(x), 0.2);
  std::array<double, 6 * kHumanoidBodies> cfrc;
  sim.get_contact_forces(cfrc.data());
  double fz = 0;
  for (int b = 0; b < kHumanoidBodies; ++b) fz += cfrc[6 * b + 5];
  const double weight = total_mass(robot) * robot.gravity;
  EXPECT_NEAR(fz, weight, 0.1 * weight);
  EXPECT_GT(sim.min_clearance(), -0.05);
}

TEST(MjHumanoid, SameActionsGiveBitIdenticalStatesWhateverCameBefore) {
  const std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(humanoid_model());
  const std::array<double, kHumanoidQvel> qvel{};
  MjHumanoid a(humanoid()), b(humanoid());
  a.reset(qpos.data(), qvel.data());
  const std::vector<double> first =
      trajectory(a, kHumanoidQpos, kHumanoidQvel, kHumanoidJoints, 0.4, 100, 3);
  trajectory(b, kHumanoidQpos, kHumanoidQvel, kHumanoidJoints, 0.4, 57, 8);
  b.reset(qpos.data(), qvel.data());
  EXPECT_EQ(trajectory(b, kHumanoidQpos, kHumanoidQvel, kHumanoidJoints, 0.4, 100, 3), first);
}

TEST(MjHumanoid, ADivergedStateThrowsInsteadOfMuJoCosSilentReset) {
  MjHumanoid sim(humanoid());
  std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(humanoid_model());
  std::array<double, kHumanoidQvel> qvel{};
  const std::vector<double> zero(kHumanoidJoints, 0.0);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), 1e11}) {
    qvel[8] = bad;  // a hip's angular speed
    sim.reset(qpos.data(), qvel.data());
    EXPECT_THROW(sim.step(zero.data()), std::runtime_error);
    EXPECT_THROW(sim.step(zero.data()), std::runtime_error);  // until a reset
  }
  qvel[8] = 0;
  sim.reset(qpos.data(), qvel.data());
  EXPECT_NO_THROW(sim.step(zero.data()));
  double q[kHumanoidQpos];
  sim.get_qpos(q);
  for (double x : q) EXPECT_TRUE(std::isfinite(x));
}

TEST(MjCompiled, BadTextIsAnErrorWithMuJoCosMessage) {
  try {
    MjCompiled bad("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>");
    FAIL() << "compiled";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocean::sim
