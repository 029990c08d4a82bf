#include "sim/humanoid.h"

#include <LinearMath/btAlignedAllocator.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>

#include "sim/humanoid_mjcf.h"

#ifdef OCEAN_WITH_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace ocean::sim {
namespace {

// Uniform in [-1, 1) from 53 random bits (the same numbers with any standard library).
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-52 - 1;
}

// gym's reset: the start pose plus U(+-0.01) on every qpos and qvel entry.
void noisy_reset(Humanoid& h, std::mt19937_64& rng) {
  std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(h.model());
  std::array<double, kHumanoidQvel> qvel{};
  for (double& q : qpos) q += 0.01 * uniform(rng);
  for (double& v : qvel) v = 0.01 * uniform(rng);
  h.reset(qpos.data(), qvel.data());
}

// Bullet's allocations (btAlignedAlloc) counted, to check that a step allocates nothing.
std::atomic<long> bullet_allocations{0};
void* counting_alloc(size_t size) {
  ++bullet_allocations;
  return std::malloc(size);
}
void counting_free(void* p) {
  std::free(p);
}

// MuJoCo 2.2.2's body_mass of gym's humanoid.xml (mj_loadXML, density 1000 on the geoms), kg.
constexpr std::array<double, kHumanoidBodies> kGymMass = {
    8.907462, 2.261947, 6.616194, 4.751751, 2.755696, 1.767146, 4.751751,
    2.755696, 1.767146, 1.661080, 1.229540, 1.661080, 1.229540};
// MuJoCo 2.2.2's body_inertia (principal moments, descending) of the same file, kg m^2.
constexpr std::array<std::array<double, 3>, kHumanoidBodies> kGymInertia = {{
    {0.173242, 0.15401, 0.0411192},
    {0.00985304, 0.00985304, 0.00374578},
    {0.052318, 0.052318, 0.0243221},
    {0.0749517, 0.0749517, 0.00822743},
    {0.032608, 0.032608, 0.00318989},
    {0.00397608, 0.00397608, 0.00397608},
    {0.0749517, 0.0749517, 0.00822743},
    {0.032608, 0.032608, 0.00318989},
    {0.00397608, 0.00397608, 0.00397608},
    {0.0159055, 0.0159055, 0.00128597},
    {0.0136672, 0.0136672, 0.000621561},
    {0.0159055, 0.0159055, 0.00128597},
    {0.0136672, 0.0136672, 0.000621561},
}};

TEST(HumanoidModel, MassesMatchMujoco) {
  const HumanoidModel& model = humanoid_model();
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const HumanoidBody& body = model.bodies[b];
    EXPECT_NEAR(body.mass, kGymMass[b], 0.01 * kGymMass[b]) << body.name;
    Eigen::Matrix3d inertia;
    const auto& i = body.inertia;
    inertia << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
    const Eigen::Vector3d moments =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(moments[2 - k], kGymInertia[b][k], 0.01 * kGymInertia[b][k]) << body.name;
  }
  // MuJoCo 2.2.2's mj_getTotalmass of gym's humanoid.xml.
  EXPECT_NEAR(total_mass(model), 42.116030, 0.01 * 42.116030);
}

TEST(HumanoidModel, DescribeHasTheExpectedFields) {
  const nlohmann::json j = describe(humanoid_model());
  for (const char* key : {"bodies", "joints", "timestep", "frame_skip", "gravity", "friction",
                          "ctrl_limit", "total_mass", "solver"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["bodies"].size(), size_t(kHumanoidBodies));
  ASSERT_EQ(j["joints"].size(), size_t(kHumanoidJoints));
  for (const char* key :
       {"name", "parent", "pos", "quat", "geoms", "joints", "mass", "com", "inertia"})
    EXPECT_TRUE(j["bodies"][0].contains(key)) << key;
  for (const char* key :
       {"name", "body", "pos", "axis", "range", "stiffness", "damping", "armature", "gear"})
    EXPECT_TRUE(j["joints"][0].contains(key)) << key;
  EXPECT_EQ(j["joints"][0]["name"], "abdomen_y");  // gym's actuator order
  EXPECT_EQ(j["joints"][5]["gear"], 300.0);        // right_hip_y
  EXPECT_DOUBLE_EQ(j["timestep"].get<double>(), 0.003);
  EXPECT_EQ(j["frame_skip"], 5);
}

TEST(Humanoid, StartPoseRoundTrips) {
  Humanoid h(humanoid_model());
  std::array<double, kHumanoidQpos> qpos;
  std::array<double, kHumanoidQvel> qvel;
  h.get_qpos(qpos.data());
  h.get_qvel(qvel.data());
  const std::array<double, kHumanoidQpos> init = humanoid_init_qpos(humanoid_model());
  for (int i = 0; i < kHumanoidQpos; ++i) EXPECT_NEAR(qpos[i], init[i], 1e-6) << i;
  for (int i = 0; i < kHumanoidQvel; ++i) EXPECT_NEAR(qvel[i], 0, 1e-6) << i;
  // The lowest geoms are the feet: sphere centre 0.1 m above the foot frame, radius 0.075 m.
  EXPECT_GT(h.min_clearance(), 0.1);
}

TEST(Humanoid, ZeroControlFallsAndComesToRest) {
  Humanoid h(humanoid_model());
  const std::array<double, kHumanoidJoints> ctrl{};
  std::array<double, kHumanoidQvel> qvel;
  double lowest = 1;
  for (int t = 0; t < 333; ++t) {  // 5 s
    h.step(ctrl.data());
    h.get_qvel(qvel.data());
    for (double v : qvel) ASSERT_TRUE(std::isfinite(v) && std::abs(v) < 50);
    lowest = std::min(lowest, h.min_clearance());
  }
  std::array<double, kHumanoidQpos> qpos;
  h.get_qpos(qpos.data());
  double com[3], com_vel[3];
  h.get_com(com, com_vel);
  // Lying on the ground (MuJoCo 2.2.2 on gym's model: torso z 0.080 m, COM z 0.114 m after 5 s).
  EXPECT_LT(qpos[2], 0.3);
  EXPECT_LT(com[2], 0.3);
  EXPECT_LT(std::hypot(com_vel[0], com_vel[1], com_vel[2]), 0.05);
  // Penetration into the ground stays below 1 cm.
  EXPECT_GT(lowest, -0.01);
  // At rest the ground carries the weight: the contact forces sum to m g upwards.
  std::array<double, 6 * kHumanoidBodies> cfrc;
  h.get_contact_forces(cfrc.data());
  double force[3] = {0, 0, 0};
  for (int b = 0; b < kHumanoidBodies; ++b)
    for (int i = 0; i < 3; ++i) force[i] += cfrc[6 * b + 3 + i];
  const double weight = total_mass(humanoid_model()) * humanoid_model().gravity;
  EXPECT_NEAR(force[2], weight, 0.05 * weight);
  EXPECT_LT(std::hypot(force[0], force[1]), 0.05 * weight);
}

TEST(Humanoid, RandomActionsStayFiniteAndWithinRange) {
  // 1e5 env steps (100 episodes of 1000 steps, gym's reset noise), actions U(-1, 1) * ctrl limit.
  const HumanoidModel& model = humanoid_model();
  Humanoid h(model);
  std::mt19937_64 rng(7);
  std::array<double, kHumanoidJoints> ctrl;
  std::array<double, kHumanoidQpos> qpos;
  std::array<double, kHumanoidQvel> qvel;
  double worst_limit = 0, lowest = 1, fastest = 0;
  for (int episode = 0; episode < 100; ++episode) {
    noisy_reset(h, rng);
    for (int t = 0; t < 1000; ++t) {
      for (double& c : ctrl) c = model.ctrl_limit * uniform(rng);
      h.step(ctrl.data());
      h.get_qpos(qpos.data());
      h.get_qvel(qvel.data());
      for (double q : qpos) ASSERT_TRUE(std::isfinite(q));
      for (double v : qvel) {
        ASSERT_TRUE(std::isfinite(v));
        fastest = std::max(fastest, std::abs(v));
      }
      for (int j = 0; j < kHumanoidJoints; ++j)
        worst_limit = std::max({worst_limit, model.joints[j].lower - qpos[7 + j],
                                qpos[7 + j] - model.joints[j].upper});
      lowest = std::min(lowest, h.min_clearance());
    }
  }
  // Limits are velocity-level rows with Bullet's error reduction, so a hinge pressed hard (by the
  // ground, say) sits slightly past its limit: below 0.1 rad here (0.077 measured). Penetration
  // stays below 2 cm, every generalised velocity below 100 (m/s or rad/s).
  EXPECT_LT(worst_limit, 0.1);
  EXPECT_GT(lowest, -0.02);
  EXPECT_LT(fastest, 100);
}

TEST(Humanoid, SameSeedSameTrajectoryBitForBit) {
  const HumanoidModel& model = humanoid_model();
  Humanoid a(model), b(model);
  std::mt19937_64 rng_a(3), rng_b(3);
  noisy_reset(a, rng_a);
  noisy_reset(b, rng_b);
  std::array<double, kHumanoidJoints> ctrl;
  std::array<double, kHumanoidQpos> qa, qb;
  std::array<double, kHumanoidQvel> va, vb;
  for (int t = 0; t < 1000; ++t) {
    for (double& c : ctrl) c = model.ctrl_limit * uniform(rng_a);
    for (int j = 0; j < kHumanoidJoints; ++j) uniform(rng_b);
    a.step(ctrl.data());
    b.step(ctrl.data());
    a.get_qpos(qa.data());
    b.get_qpos(qb.data());
    a.get_qvel(va.data());
    b.get_qvel(vb.data());
    ASSERT_EQ(std::memcmp(qa.data(), qb.data(), sizeof(qa)), 0) << "step " << t;
    ASSERT_EQ(std::memcmp(va.data(), vb.data(), sizeof(va)), 0) << "step " << t;
  }
  // A reset does not remember the past: re-running from the same reset repeats the trajectory.
  std::mt19937_64 rng_c(3);
  noisy_reset(a, rng_c);
  Humanoid c(model);
  std::mt19937_64 rng_d(3);
  noisy_reset(c, rng_d);
  for (int t = 0; t < 200; ++t) {
    for (double& x : ctrl) x = model.ctrl_limit * uniform(rng_c);
    a.step(ctrl.data());
    c.step(ctrl.data());
  }
  a.get_qpos(qa.data());
  c.get_qpos(qb.data());
  EXPECT_EQ(std::memcmp(qa.data(), qb.data(), sizeof(qa)), 0);
}

TEST(Humanoid, ThreadsShareNothing) {
  // Two humanoids stepped at once on two threads follow the same trajectories as one at a time.
  const HumanoidModel& model = humanoid_model();
  std::array<std::array<double, kHumanoidQpos>, 2> sequential, threaded;
  auto run = [&](unsigned seed, std::array<double, kHumanoidQpos>* qpos) {
    Humanoid h(model);
    std::mt19937_64 rng(seed);
    noisy_reset(h, rng);
    std::array<double, kHumanoidJoints> ctrl;
    for (int t = 0; t < 300; ++t) {
      for (double& c : ctrl) c = model.ctrl_limit * uniform(rng);
      h.step(ctrl.data());
    }
    h.get_qpos(qpos->data());
  };
  for (int i = 0; i < 2; ++i) run(i, &sequential[i]);
  std::thread other(run, 1, &threaded[1]);
  run(0, &threaded[0]);
  other.join();
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(std::memcmp(sequential[i].data(), threaded[i].data(), sizeof(sequential[i])), 0);
}

TEST(Humanoid, ActuatorForcesAreGearTimesClippedCtrl) {
  const HumanoidModel& model = humanoid_model();
  Humanoid h(model);
  std::array<double, kHumanoidJoints> ctrl;
  for (int j = 0; j < kHumanoidJoints; ++j) ctrl[j] = (j % 3 - 1) * 0.3 * (j % 2 ? 1 : 5);
  h.step(ctrl.data());
  std::array<double, kHumanoidJoints> tau;
  h.get_actuator_forces(tau.data());
  for (int j = 0; j < kHumanoidJoints; ++j)
    EXPECT_DOUBLE_EQ(
        tau[j], model.joints[j].gear * std::clamp(ctrl[j], -model.ctrl_limit, model.ctrl_limit));
}

TEST(Humanoid, StepAllocatesNothingAtRest) {
  btAlignedAllocSetCustom(counting_alloc, counting_free);
  {
    Humanoid h(humanoid_model());
    const std::array<double, kHumanoidJoints> ctrl{};
    for (int t = 0; t < 300; ++t) h.step(ctrl.data());  // fall; the contact pools grow
    const long before = bullet_allocations.load();
    for (int t = 0; t < 300; ++t) h.step(ctrl.data());
    EXPECT_EQ(bullet_allocations.load(), before);
  }
  btAlignedAllocSetCustom(std::malloc, std::free);
}

#ifdef OCEAN_WITH_MUJOCO
// MuJoCo's model of our MJCF (the same bodies and geoms) and our model agree, and so do the body
// frames, velocities and inertias of MuJoCo's kinematics and of our Bullet state at a random pose.
TEST(HumanoidMjcf, MujocoAgreesWithOurModel) {
  const HumanoidModel& model = humanoid_model();
  const std::string xml = humanoid_mjcf(model);
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  ASSERT_EQ(mj_makeEmptyFileVFS(&vfs, "humanoid.xml", static_cast<int>(xml.size())), 0);
  std::memcpy(vfs.filedata[0], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("humanoid.xml", &vfs, error, sizeof(error));
  mj_deleteVFS(&vfs);
  ASSERT_NE(m, nullptr) << error;
  ASSERT_EQ(m->nbody, kHumanoidBodies + 1);
  ASSERT_EQ(m->nu, kHumanoidJoints);
  EXPECT_NEAR(mj_getTotalmass(m), total_mass(model), 1e-9);
  for (int b = 0; b < kHumanoidBodies; ++b)
    EXPECT_NEAR(m->body_mass[b + 1], model.bodies[b].mass, 1e-9) << model.bodies[b].name;

  std::mt19937_64 rng(11);
  std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(model);
  std::array<double, kHumanoidQvel> qvel;
  for (double& q : qpos) q += 0.5 * uniform(rng);
  for (double& v : qvel) v = uniform(rng);
  Humanoid h(model);
  h.reset(qpos.data(), qvel.data());

  mjData* d = mj_makeData(m);
  const double norm =
      std::sqrt(qpos[3] * qpos[3] + qpos[4] * qpos[4] + qpos[5] * qpos[5] + qpos[6] * qpos[6]);
  for (int i = 0; i < 7; ++i) d->qpos[i] = i >= 3 ? qpos[i] / norm : qpos[i];
  for (int i = 0; i < 6; ++i) d->qvel[i] = qvel[i];
  for (int j = 0; j < kHumanoidJoints; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, std::string(model.joints[j].name).c_str());
    ASSERT_GE(id, 0);
    d->qpos[m->jnt_qposadr[id]] = qpos[7 + j];
    d->qvel[m->jnt_dofadr[id]] = qvel[6 + j];
    EXPECT_EQ(m->actuator_trnid[2 * j], id);  // actuator j drives our joint j
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * j], model.joints[j].gear);
  }
  mj_forward(m, d);

  // Bullet stores the state in float: agreement to 1e-5.
  std::array<double, 3 * kHumanoidBodies> pos;
  std::array<double, 4 * kHumanoidBodies> quat;
  std::array<double, 6 * kHumanoidBodies> cvel;
  std::array<double, 10 * kHumanoidBodies> cinert;
  h.get_body_frames(pos.data(), quat.data());
  h.get_body_velocities(cvel.data());
  h.get_body_inertias(cinert.data());
  for (int b = 0; b < kHumanoidBodies; ++b) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(pos[3 * b + i], d->xpos[3 * (b + 1) + i], 1e-5);
    double dot = 0;
    for (int i = 0; i < 4; ++i) dot += quat[4 * b + i] * d->xquat[4 * (b + 1) + i];
    EXPECT_NEAR(std::abs(dot), 1, 1e-5) << model.bodies[b].name;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(cvel[6 * b + i], d->cvel[6 * (b + 1) + i], 1e-5);
    for (int i = 0; i < 10; ++i) EXPECT_NEAR(cinert[10 * b + i], d->cinert[10 * (b + 1) + i], 1e-5);
  }
  double com[3], com_vel[3];
  h.get_com(com, com_vel);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(com[i], d->subtree_com[3 + i], 1e-5);
  mj_deleteData(d);
  mj_deleteModel(m);
}
#endif

}  // namespace
}  // namespace ocean::sim
