#include "sim/humanoid.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace ocean::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Bullet clamps every generalised velocity to this (its default, 100, could bind on a fast swing).
constexpr double kMaxCoordinateVelocity = 1000;
// Collision filter bit of the ground; body b has bit b + 1.
constexpr int kGroundGroup = 1;

constexpr double deg(double degrees) {
  return degrees * std::numbers::pi / 180;
}

Vec3 vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
btVector3 bt_vec(const Vec3& v) {
  return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())};
}
Vec3 eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
btMatrix3x3 bt_mat(const Mat3& m) {
  return {btScalar(m(0, 0)), btScalar(m(0, 1)), btScalar(m(0, 2)),
          btScalar(m(1, 0)), btScalar(m(1, 1)), btScalar(m(1, 2)),
          btScalar(m(2, 0)), btScalar(m(2, 1)), btScalar(m(2, 2))};
}
Mat3 eig(const btMatrix3x3& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
btQuaternion bt_quat(const Mat3& m) {
  btQuaternion q;
  bt_mat(m).getRotation(q);
  return q;
}
// The symmetric tensor of MuJoCo's 6-vector (xx, yy, zz, xy, xz, yz).
Mat3 tensor(const std::array<double, 6>& i) {
  Mat3 m;
  m << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
  return m;
}
// Inertia of a point mass at offset d about the origin (parallel-axis term).
Mat3 shift(double mass, const Vec3& d) {
  return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}
// A right-handed orthonormal frame whose column `column` is the unit vector `axis`.
Mat3 frame_with(const Vec3& axis, int column) {
  Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 b = axis.cross(helper).normalized();
  Vec3 c = axis.cross(b);
  Mat3 m;
  m.col(column) = axis;
  m.col((column + 1) % 3) = b;
  m.col((column + 2) % 3) = c;
  return m;
}
// Principal axes (columns, right-handed) and moments of a symmetric inertia tensor.
void principal_axes(const Mat3& inertia, Mat3* axes, Vec3* moments) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(inertia);
  *axes = solver.eigenvectors();
  *moments = solver.eigenvalues();
  if (axes->determinant() < 0) axes->col(2) *= -1;
}

// Mass, centre of mass and inertia (about its centre, body frame) of one geom at `density`, as
// MuJoCo computes them: a capsule is a cylinder of the axis length plus two hemispheres.
void geom_mass(const HumanoidGeom& g, double density, double* mass, Vec3* com, Mat3* inertia) {
  const double r = g.radius;
  const double sphere_mass = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  if (g.shape == GeomShape::kSphere) {
    *mass = sphere_mass;
    *com = vec(g.from);
    *inertia = 0.4 * sphere_mass * r * r * Mat3::Identity();
    return;
  }
  const Vec3 a = vec(g.from), b = vec(g.to);
  const double length = (b - a).norm();
  const Vec3 u = (b - a) / length;
  const double cylinder_mass = density * std::numbers::pi * r * r * length;
  const double axial = cylinder_mass * r * r / 2 + sphere_mass * 0.4 * r * r;
  const double transverse = cylinder_mass * (3 * r * r + length * length) / 12 +
                            sphere_mass * (0.4 * r * r + length * length / 4 + 3 * length * r / 8);
  *mass = cylinder_mass + sphere_mass;
  *com = (a + b) / 2;
  *inertia = transverse * (Mat3::Identity() - u * u.transpose()) + axial * u * u.transpose();
}

void set_mass_properties(HumanoidBody& body, double density) {
  std::array<double, 3> masses{};
  std::array<Vec3, 3> coms;
  std::array<Mat3, 3> inertias;
  double mass = 0;
  Vec3 moment = Vec3::Zero();
  for (int g = 0; g < body.geom_count; ++g) {
    geom_mass(body.geoms[g], density, &masses[g], &coms[g], &inertias[g]);
    mass += masses[g];
    moment += masses[g] * coms[g];
  }
  const Vec3 com = moment / mass;
  Mat3 inertia = Mat3::Zero();
  for (int g = 0; g < body.geom_count; ++g)
    inertia += inertias[g] + shift(masses[g], coms[g] - com);
  body.mass = mass;
  body.com = {com.x(), com.y(), com.z()};
  body.inertia = {inertia(0, 0), inertia(1, 1), inertia(2, 2),
                  inertia(0, 1), inertia(0, 2), inertia(1, 2)};
}

HumanoidGeom capsule(std::string_view name, std::array<double, 3> from, std::array<double, 3> to,
                     double radius) {
  return {name, GeomShape::kCapsule, from, to, radius};
}
HumanoidGeom sphere(std::string_view name, std::array<double, 3> centre, double radius) {
  return {name, GeomShape::kSphere, centre, centre, radius};
}
HumanoidJoint hinge(std::string_view name, int body, std::array<double, 3> pos,
                    std::array<double, 3> axis, double lower_deg, double upper_deg,
                    double stiffness, double damping, double armature, double gear) {
  const Vec3 u = vec(axis).normalized();
  return {name,    body,     pos, {u.x(), u.y(), u.z()}, deg(lower_deg), deg(upper_deg), stiffness,
          damping, armature, gear};
}

// A body whose only geom is a capsule: its collider is the capsule itself (no compound shape).
bool is_single_capsule(const HumanoidBody& body) {
  return body.geom_count == 1 && body.geoms[0].shape == GeomShape::kCapsule;
}

// One Bullet link (or the base) at the start pose.
struct LinkSpec {
  int parent = -1;              // Bullet index of the parent link, -1: the base
  int body = -1;                // model body it carries, -1: an intermediate link of a hinge chain
  int joint = -1;               // model joint that turns it, -1: fixed to its parent (or the base)
  double mass = 0;              // kg
  Vec3 moments = Vec3::Zero();  // principal moments of inertia, kg m^2
  Mat3 rot = Mat3::Identity();  // link frame axes in the world
  Vec3 pos = Vec3::Zero();      // link frame origin (its centre of mass) in the world, m
  Vec3 pivot = Vec3::Zero();    // hinge pivot in the world, m
  Vec3 axis = Vec3::Zero();     // hinge axis in the world
};

// How the model maps onto a btMultiBody.
struct Layout {
  LinkSpec base;                                      // the torso
  std::vector<LinkSpec> links;                        // parents before children
  std::array<int, kHumanoidBodies> body_link{};       // Bullet link of each body (-1: base)
  std::array<int, kHumanoidJoints> joint_link{};      // Bullet link turned by each joint
  std::array<Mat3, kHumanoidBodies> principal{};      // link axes in the body frame
  std::array<int, kHumanoidBodies> collision_mask{};  // bodies (bit b + 1) and ground it touches
};

Layout make_layout(const HumanoidModel& model) {
  Layout layout;
  std::array<Mat3, kHumanoidBodies> frame_rot;  // body frames at the start pose
  std::array<Vec3, kHumanoidBodies> frame_pos;
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const HumanoidBody& body = model.bodies[b];
    const Eigen::Quaterniond q(body.quat[0], body.quat[1], body.quat[2], body.quat[3]);
    if (body.parent < 0) {
      frame_rot[b] = q.toRotationMatrix();
      frame_pos[b] = Vec3(0, 0, model.start_height);
    } else {
      frame_rot[b] = frame_rot[body.parent] * q.toRotationMatrix();
      frame_pos[b] = frame_pos[body.parent] + frame_rot[body.parent] * vec(body.pos);
    }
    const Mat3& rot = frame_rot[b];
    Mat3 inertia = tensor(body.inertia);
    int parent = body.parent < 0 ? -1 : layout.body_link[body.parent];
    for (int k = 0; k < body.joint_count; ++k) {
      const HumanoidJoint& joint = model.joints[body.joints[k]];
      const Vec3 axis = rot * vec(joint.axis);
      const Vec3 pivot = frame_pos[b] + rot * vec(joint.pos);
      if (k + 1 < body.joint_count) {
        LinkSpec chain;
        chain.parent = parent;
        chain.joint = body.joints[k];
        chain.mass = kHumanoidChainMass;
        chain.moments = Vec3::Constant(kHumanoidChainInertia) + joint.armature * Vec3::UnitX();
        chain.rot = frame_with(axis, 0);
        chain.pos = pivot;
        chain.pivot = pivot;
        chain.axis = axis;
        layout.joint_link[body.joints[k]] = static_cast<int>(layout.links.size());
        parent = static_cast<int>(layout.links.size());
        layout.links.push_back(chain);
      }
    }
    LinkSpec link;
    link.parent = parent;
    link.body = b;
    link.mass = body.mass;
    const int last = body.joint_count > 0 ? body.joints[body.joint_count - 1] : -1;  // turns it
    const Vec3 axis = last >= 0 ? vec(model.joints[last].axis) : Vec3::Zero();
    const double armature = last >= 0 ? model.joints[last].armature : 0.0;
    if (is_single_capsule(body)) {
      // Keep the capsule axis u a principal axis (so that the capsule needs no compound shape):
      // the armature goes on u and on the hinge axis's part across u, in proportion. Exact for a
      // hinge along or across the capsule (all but hip_y, 1.7 deg off the thigh's normal plane,
      // which gets 0.998 of its armature about its axis).
      const Vec3 u = (vec(body.geoms[0].to) - vec(body.geoms[0].from)).normalized();
      const Vec3 across = axis - axis.dot(u) * u;
      Mat3 frame = frame_with(u, 1);
      if (across.norm() > 1e-9) {
        frame.col(0) = across.normalized();
        frame.col(2) = frame.col(0).cross(u);
      }
      inertia += armature * (axis.dot(u) * axis.dot(u) * u * u.transpose() +
                             across.squaredNorm() * frame.col(0) * frame.col(0).transpose());
      layout.principal[b] = frame;
      link.moments = (frame.transpose() * inertia * frame).diagonal();
    } else {
      inertia += armature * axis * axis.transpose();
      principal_axes(inertia, &layout.principal[b], &link.moments);
    }
    link.rot = rot * layout.principal[b];
    link.pos = frame_pos[b] + rot * vec(body.com);
    link.joint = last;
    link.pivot = frame_pos[b] + rot * (last >= 0 ? vec(model.joints[last].pos) : Vec3::Zero());
    link.axis = rot * axis;
    if (body.parent < 0) {
      layout.base = link;
      layout.body_link[b] = -1;
    } else {
      if (link.joint >= 0) layout.joint_link[link.joint] = static_cast<int>(layout.links.size());
      layout.body_link[b] = static_cast<int>(layout.links.size());
      layout.links.push_back(link);
    }
  }
  // MuJoCo's contact filter: bodies welded together (a foot and its shin) do not collide, nor do
  // a (welded) body and its (welded) parent; everything touches the ground.
  std::array<int, kHumanoidBodies> weld{};
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const HumanoidBody& body = model.bodies[b];
    weld[b] = (body.parent < 0 || body.joint_count > 0) ? b : weld[body.parent];
  }
  auto weld_parent = [&](int b) {
    const int parent = model.bodies[weld[b]].parent;
    return parent < 0 ? -1 : weld[parent];
  };
  for (int a = 0; a < kHumanoidBodies; ++a) {
    int mask = kGroundGroup;
    for (int b = 0; b < kHumanoidBodies; ++b) {
      const bool filtered =
          weld[a] == weld[b] || weld_parent(a) == weld[b] || weld_parent(b) == weld[a];
      if (!filtered) mask |= 1 << (b + 1);
    }
    layout.collision_mask[a] = mask;
  }
  return layout;
}

// MuJoCo gives the body geoms condim 1: contacts between two bodies of the robot are frictionless
// (only the floor has friction). Bullet multiplies the two frictions, so those contact points get
// their friction set to 0 just before every solve.
class HumanoidWorld final : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;

  void solveConstraints(btContactSolverInfo& info) override {
    btDispatcher* dispatcher = getDispatcher();
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
      btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
      if (manifold->getBody0()->getUserIndex() < 0 || manifold->getBody1()->getUserIndex() < 0)
        continue;
      for (int k = 0; k < manifold->getNumContacts(); ++k)
        manifold->getContactPoint(k).m_combinedFriction = 0;
    }
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }
};

// Bullet's multibody solver sizes its row buffers with exact resizes, so each new record number of
// constraint rows reallocates them; reserving room for kReservedRows rows up front lets a step
// allocate nothing (a step of the humanoid on the ground has some 15 rows, a few dozen at most).
class HumanoidSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit HumanoidSolver(int dofs) {
    const int per_row = 2 * (6 + dofs);  // Jacobians of both sides of a row
    m_data.m_jacobians.reserve(kReservedRows * per_row);
    m_data.m_deltaVelocitiesUnitImpulse.reserve(kReservedRows * per_row);
    m_multiBodyNonContactConstraints.reserve(2 * kHumanoidJoints);
    m_multiBodyNormalContactConstraints.reserve(kReservedRows);
    m_multiBodyFrictionContactConstraints.reserve(2 * kReservedRows);
  }

 private:
  static constexpr int kReservedRows = 512;
};

// A hinge range as Bullet's joint limit, with two changes.
// Islands: Bullet files a joint limit under the simulation island of its link's collider, or else
// of its parent link's; a hinge between two chain links (the hips' middle hinge: neither has a
// collider) lands in no island and is never solved. The whole humanoid is one island: the torso's.
// Rows: Bullet adds a row only once the hinge is past its limit, so a fast hinge overshoots by
// about qdot * dt. Here a row is also added when the hinge could reach its limit within this step
// (a speculative row, as Bullet does for contacts): it lets the hinge close the gap and no more.
class JointLimit final : public btMultiBodyJointLimitConstraint {
 public:
  using btMultiBodyJointLimitConstraint::btMultiBodyJointLimitConstraint;

  int getIslandIdA() const override { return m_bodyA->getBaseCollider()->getIslandTag(); }
  int getIslandIdB() const override { return m_bodyB->getBaseCollider()->getIslandTag(); }

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    const btScalar q = m_bodyA->getJointPos(m_linkA);
    const btScalar qdot = m_bodyA->getJointVel(m_linkA);
    const btScalar dt = info.m_timeStep;
    for (int row = 0; row < 2; ++row) {  // row 0: lower limit, row 1: upper limit
      const btScalar gap = row == 0 ? q - m_lowerBound : m_upperBound - q;  // < 0: past it
      const btScalar closing = row == 0 ? -qdot : qdot;                     // rate gap shrinks
      if (gap > 0 && gap >= kSpeculation * closing * dt) continue;
      setPosition(row, gap);
      btMultiBodySolverConstraint& c = rows.expandNonInitializing();
      c.m_orgConstraint = this;
      c.m_orgDofIndex = row;
      c.m_multiBodyA = m_bodyA;
      c.m_multiBodyB = m_bodyB;
      const btVector3 zero(0, 0, 0);
      const btScalar rel_vel =
          fillMultiBodyConstraint(c, data, jacobianA(row), jacobianB(row), zero, zero, zero, zero,
                                  0, info, 0, m_maxAppliedImpulse);
      const btMultibodyLink& link = m_bodyA->getLink(m_linkA);
      const btVector3 axis =
          btScalar(row == 0 ? 1 : -1) *
          quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_topVec);
      c.m_contactNormal1.setZero();
      c.m_contactNormal2.setZero();
      c.m_relpos1CrossNormal = axis;
      c.m_relpos2CrossNormal = -axis;
      if (gap > 0) {
        // Speculative: the new rate may close at most the gap within the step.
        c.m_rhs = (-gap / dt - rel_vel) * c.m_jacDiagABInv;
        c.m_rhsPenetration = 0;
        continue;
      }
      // Past the limit: Bullet's own rule (stop, and push back with its error reduction).
      const bool split = info.m_splitImpulse && gap <= info.m_splitImpulsePenetrationThreshold;
      const btScalar push = -gap * (split ? info.m_erp2 : info.m_erp) / dt * c.m_jacDiagABInv;
      c.m_rhs = -rel_vel * c.m_jacDiagABInv + (split ? 0 : push);
      c.m_rhsPenetration = split ? push : 0;
    }
  }

 private:
  // A row is added when the hinge could reach its limit within kSpeculation steps at its rate.
  static constexpr btScalar kSpeculation = 2;
};

}  // namespace

HumanoidModel make_humanoid_model() {
  HumanoidModel m;
  // Bodies: gym's humanoid.xml (frames, geoms). Joints per body in MuJoCo's order of application.
  m.bodies[0] = {
      "torso",
      -1,
      {0, 0, 0},
      {1, 0, 0, 0},
      {capsule("torso1", {0, -.07, 0}, {0, .07, 0}, .07), sphere("head", {0, 0, .19}, .09),
       capsule("uwaist", {-.01, -.06, -.12}, {-.01, .06, -.12}, .06)},
      3,
      {},
      0};
  m.bodies[1] = {"lwaist",
                 0,
                 {-.01, 0, -.26},
                 {1, 0, -.002, 0},
                 {capsule("lwaist", {0, -.06, 0}, {0, .06, 0}, .06)},
                 1,
                 {1, 0},
                 2};
  m.bodies[2] = {"pelvis",
                 1,
                 {0, 0, -.165},
                 {1, 0, -.002, 0},
                 {capsule("butt", {-.02, -.07, 0}, {-.02, .07, 0}, .09)},
                 1,
                 {2},
                 1};
  m.bodies[3] = {"right_thigh",
                 2,
                 {0, -.1, -.04},
                 {1, 0, 0, 0},
                 {capsule("right_thigh1", {0, 0, 0}, {0, .01, -.34}, .06)},
                 1,
                 {3, 4, 5},
                 3};
  m.bodies[4] = {"right_shin",
                 3,
                 {0, .01, -.403},
                 {1, 0, 0, 0},
                 {capsule("right_shin1", {0, 0, 0}, {0, 0, -.3}, .049)},
                 1,
                 {6},
                 1};
  m.bodies[5] = {
      "right_foot", 4, {0, 0, -.45}, {1, 0, 0, 0}, {sphere("right_foot", {0, 0, .1}, .075)}, 1,
      {},           0};
  m.bodies[6] = {"left_thigh",
                 2,
                 {0, .1, -.04},
                 {1, 0, 0, 0},
                 {capsule("left_thigh1", {0, 0, 0}, {0, -.01, -.34}, .06)},
                 1,
                 {7, 8, 9},
                 3};
  m.bodies[7] = {"left_shin",
                 6,
                 {0, -.01, -.403},
                 {1, 0, 0, 0},
                 {capsule("left_shin1", {0, 0, 0}, {0, 0, -.3}, .049)},
                 1,
                 {10},
                 1};
  m.bodies[8] = {
      "left_foot", 7, {0, 0, -.45}, {1, 0, 0, 0}, {sphere("left_foot", {0, 0, .1}, .075)}, 1,
      {},          0};
  m.bodies[9] = {"right_upper_arm",
                 0,
                 {0, -.17, .06},
                 {1, 0, 0, 0},
                 {capsule("right_uarm1", {0, 0, 0}, {.16, -.16, -.16}, .04)},
                 1,
                 {11, 12},
                 2};
  m.bodies[10] = {"right_lower_arm",
                  9,
                  {.18, -.18, -.18},
                  {1, 0, 0, 0},
                  {capsule("right_larm", {.01, .01, .01}, {.17, .17, .17}, .031),
                   sphere("right_hand", {.18, .18, .18}, .04)},
                  2,
                  {13},
                  1};
  m.bodies[11] = {"left_upper_arm",
                  0,
                  {0, .17, .06},
                  {1, 0, 0, 0},
                  {capsule("left_uarm1", {0, 0, 0}, {.16, .16, -.16}, .04)},
                  1,
                  {14, 15},
                  2};
  m.bodies[12] = {"left_lower_arm",
                  11,
                  {.18, .18, -.18},
                  {1, 0, 0, 0},
                  {capsule("left_larm", {.01, -.01, .01}, {.17, -.17, .17}, .031),
                   sphere("left_hand", {.18, -.18, .18}, .04)},
                  2,
                  {16},
                  1};
  // Hinges in gym's actuator order: name, body, pivot, axis, range (deg), stiffness, damping,
  // armature, gear. Where gym's joint sets no value, its defaults apply (damping 1, stiffness 0).
  m.joints = {
      hinge("abdomen_y", 1, {0, 0, .065}, {0, 1, 0}, -75, 30, 10, 5, .02, 100),
      hinge("abdomen_z", 1, {0, 0, .065}, {0, 0, 1}, -45, 45, 20, 5, .02, 100),
      hinge("abdomen_x", 2, {0, 0, .1}, {1, 0, 0}, -35, 35, 10, 5, .02, 100),
      hinge("right_hip_x", 3, {0, 0, 0}, {1, 0, 0}, -25, 5, 10, 5, .01, 100),
      hinge("right_hip_z", 3, {0, 0, 0}, {0, 0, 1}, -60, 35, 10, 5, .01, 100),
      hinge("right_hip_y", 3, {0, 0, 0}, {0, 1, 0}, -110, 20, 20, 5, .008, 300),
      hinge("right_knee", 4, {0, 0, .02}, {0, -1, 0}, -160, -2, 0, 1, .006, 200),
      hinge("left_hip_x", 6, {0, 0, 0}, {-1, 0, 0}, -25, 5, 10, 5, .01, 100),
      hinge("left_hip_z", 6, {0, 0, 0}, {0, 0, -1}, -60, 35, 10, 5, .01, 100),
      hinge("left_hip_y", 6, {0, 0, 0}, {0, 1, 0}, -120, 20, 20, 5, .01, 300),
      hinge("left_knee", 7, {0, 0, .02}, {0, -1, 0}, -160, -2, 1, 1, .006, 200),
      hinge("right_shoulder1", 9, {0, 0, 0}, {2, 1, 1}, -85, 60, 1, 1, .0068, 25),
      hinge("right_shoulder2", 9, {0, 0, 0}, {0, -1, 1}, -85, 60, 1, 1, .0051, 25),
      hinge("right_elbow", 10, {0, 0, 0}, {0, -1, 1}, -90, 50, 0, 1, .0028, 25),
      hinge("left_shoulder1", 11, {0, 0, 0}, {2, -1, 1}, -60, 85, 1, 1, .0068, 25),
      hinge("left_shoulder2", 11, {0, 0, 0}, {0, 1, 1}, -60, 85, 1, 1, .0051, 25),
      hinge("left_elbow", 12, {0, 0, 0}, {0, -1, -1}, -90, 50, 0, 1, .0028, 25),
  };
  for (HumanoidBody& body : m.bodies) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(body.quat[0], body.quat[1], body.quat[2], body.quat[3]).normalized();
    body.quat = {q.w(), q.x(), q.y(), q.z()};
    set_mass_properties(body, m.density);
  }
  return m;
}

const HumanoidModel& humanoid_model() {
  static const HumanoidModel model = make_humanoid_model();
  return model;
}

double total_mass(const HumanoidModel& model) {
  double mass = 0;
  for (const HumanoidBody& body : model.bodies) mass += body.mass;
  return mass;
}

std::array<double, kHumanoidQpos> humanoid_init_qpos(const HumanoidModel& model) {
  std::array<double, kHumanoidQpos> qpos{};
  qpos[2] = model.start_height;
  qpos[3] = 1;
  return qpos;
}

nlohmann::json describe(const HumanoidModel& model) {
  nlohmann::json bodies = nlohmann::json::array();
  for (const HumanoidBody& body : model.bodies) {
    nlohmann::json geoms = nlohmann::json::array();
    for (int g = 0; g < body.geom_count; ++g) {
      const HumanoidGeom& geom = body.geoms[g];
      nlohmann::json j = {{"name", geom.name}, {"radius", geom.radius}};
      if (geom.shape == GeomShape::kCapsule) {
        j["shape"] = "capsule";
        j["from"] = geom.from;
        j["to"] = geom.to;
      } else {
        j["shape"] = "sphere";
        j["centre"] = geom.from;
      }
      geoms.push_back(j);
    }
    nlohmann::json joints = nlohmann::json::array();
    for (int k = 0; k < body.joint_count; ++k) joints.push_back(model.joints[body.joints[k]].name);
    bodies.push_back({{"name", body.name},
                      {"parent", body.parent < 0 ? nlohmann::json(nullptr)
                                                 : nlohmann::json(model.bodies[body.parent].name)},
                      {"pos", body.pos},
                      {"quat", body.quat},
                      {"geoms", geoms},
                      {"joints", joints},
                      {"mass", body.mass},
                      {"com", body.com},
                      {"inertia", body.inertia}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (const HumanoidJoint& joint : model.joints)
    joints.push_back({{"name", joint.name},
                      {"type", "hinge"},
                      {"body", model.bodies[joint.body].name},
                      {"pos", joint.pos},
                      {"axis", joint.axis},
                      {"range", {joint.lower, joint.upper}},
                      {"stiffness", joint.stiffness},
                      {"damping", joint.damping},
                      {"armature", joint.armature},
                      {"gear", joint.gear}});
  return {{"name", "humanoid"},
          {"engine", "bullet"},
          {"units", "SI; angles in rad; inertia (xx, yy, zz, xy, xz, yz) about com, body frame"},
          {"root", "free (6 DoF) torso"},
          {"bodies", bodies},
          {"joints", joints},
          {"total_mass", total_mass(model)},
          {"timestep", model.timestep},
          {"frame_skip", model.frame_skip},
          {"gravity", model.gravity},
          {"density", model.density},
          {"friction", model.friction},
          {"ctrl_limit", model.ctrl_limit},
          {"start_height", model.start_height},
          {"joint_order", "gym's actuator order (MuJoCo's qpos order swaps the first two)"},
          {"contacts",
           {{"floor", "every body, friction as above"},
            {"self", "every body pair but welded or parent-child ones, frictionless"},
            {"friction_cone", "pyramid: 2 directions per contact, |f_i| <= friction * f_n"}}},
          {"solver",
           {{"type", "btMultiBodyConstraintSolver (PGS), semi-implicit Euler"},
            {"iterations", model.solver_iterations},
            {"chain_link_mass", kHumanoidChainMass},
            {"chain_link_inertia", kHumanoidChainInertia}}}};
}

// Everything Bullet: shapes (kept across resets) and the world rebuilt by each reset.
struct Humanoid::World {
  // The dynamics world and what it points at; members are destroyed bottom-up, world first.
  struct Physics {
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher{&config};
    btDbvtBroadphase broadphase;
    HumanoidSolver solver{kHumanoidJoints};
    btCollisionObject ground;
    std::unique_ptr<btMultiBody> body;
    std::array<std::unique_ptr<btMultiBodyLinkCollider>, kHumanoidBodies> colliders;
    std::array<std::unique_ptr<JointLimit>, kHumanoidJoints> limits;
    HumanoidWorld world{&dispatcher, &broadphase, &solver, &config};
  };

  // The collider of each body: its geom itself when it has one (a capsule along the link's y
  // axis, which make_layout made principal, or a sphere at the centre of mass), else a compound.
  explicit World(const HumanoidModel& model)
      : layout(make_layout(model)), ground(btVector3(0, 0, 1), 0) {
    for (int b = 0; b < kHumanoidBodies; ++b) {
      const HumanoidBody& body = model.bodies[b];
      const Mat3 to_link = layout.principal[b].transpose();  // body frame -> link frame
      std::unique_ptr<btCompoundShape> compound;
      if (body.geom_count > 1) compound = std::make_unique<btCompoundShape>(false, body.geom_count);
      for (int g = 0; g < body.geom_count; ++g) {
        const HumanoidGeom& geom = body.geoms[g];
        const Vec3 from = vec(geom.from), to = vec(geom.to);
        Mat3 axes = Mat3::Identity();
        std::unique_ptr<btConvexShape> shape;
        if (geom.shape == GeomShape::kCapsule) {
          axes = frame_with((to - from).normalized(), 1);  // btCapsuleShape runs along y
          shape =
              std::make_unique<btCapsuleShape>(btScalar(geom.radius), btScalar((to - from).norm()));
        } else {
          shape = std::make_unique<btSphereShape>(btScalar(geom.radius));
        }
        if (!compound) {
          shapes[b] = std::move(shape);
          break;
        }
        const btTransform offset(bt_quat(to_link * axes),
                                 bt_vec(to_link * ((from + to) / 2 - vec(body.com))));
        compound->addChildShape(offset, shape.get());
        children.push_back(std::move(shape));
      }
      if (compound) shapes[b] = std::move(compound);
    }
    const int num_links = static_cast<int>(layout.links.size());
    link_omega.resize(num_links + 1);
    link_vel.resize(num_links + 1);
  }

  // The Bullet link of body b in the world: principal axes and origin (centre of mass).
  btTransform link_transform(int b) const { return physics->colliders[b]->getWorldTransform(); }

  Layout layout;
  btStaticPlaneShape ground;
  std::array<std::unique_ptr<btCollisionShape>, kHumanoidBodies> shapes;
  std::vector<std::unique_ptr<btConvexShape>> children;  // of the compound shapes
  std::unique_ptr<Physics> physics;
  btAlignedObjectArray<btQuaternion> scratch_rot;  // for updateCollisionObjectWorldTransforms
  btAlignedObjectArray<btVector3> scratch_pos;
  btAlignedObjectArray<btVector3> link_omega;  // compTreeLinkVelocities output (local)
  btAlignedObjectArray<btVector3> link_vel;
};

Humanoid::Humanoid(const HumanoidModel& model)
    : model_(&model), world_(std::make_unique<World>(model)) {
  const std::array<double, kHumanoidQpos> qpos = humanoid_init_qpos(model);
  const std::array<double, kHumanoidQvel> qvel{};
  reset(qpos.data(), qvel.data());
}

Humanoid::~Humanoid() = default;

void Humanoid::reset(const double* qpos, const double* qvel) {
  const HumanoidModel& model = *model_;
  const Layout& layout = world_->layout;
  world_->physics.reset();
  world_->physics = std::make_unique<World::Physics>();
  World::Physics& p = *world_->physics;

  // The multibody at the start pose.
  const int num_links = static_cast<int>(layout.links.size());
  p.body = std::make_unique<btMultiBody>(num_links, btScalar(layout.base.mass),
                                         bt_vec(layout.base.moments), false, false);
  btMultiBody& mb = *p.body;
  for (int i = 0; i < num_links; ++i) {
    const LinkSpec& link = layout.links[i];
    const LinkSpec& parent = link.parent < 0 ? layout.base : layout.links[link.parent];
    const btQuaternion parent_to_this = bt_quat(link.rot.transpose() * parent.rot);
    const btVector3 parent_com_to_pivot =
        bt_vec(parent.rot.transpose() * (link.pivot - parent.pos));
    const btVector3 pivot_to_com = bt_vec(link.rot.transpose() * (link.pos - link.pivot));
    if (link.joint >= 0) {
      mb.setupRevolute(i, btScalar(link.mass), bt_vec(link.moments), link.parent, parent_to_this,
                       bt_vec(link.rot.transpose() * link.axis), parent_com_to_pivot, pivot_to_com);
    } else {
      mb.setupFixed(i, btScalar(link.mass), bt_vec(link.moments), link.parent, parent_to_this,
                    parent_com_to_pivot, pivot_to_com, false);
    }
  }
  mb.finalizeMultiDof();
  mb.setLinearDamping(0);
  mb.setAngularDamping(0);
  mb.setMaxCoordinateVelocity(btScalar(kMaxCoordinateVelocity));
  mb.setHasSelfCollision(true);

  // The requested state.
  const Vec3 origin(qpos[0], qpos[1], qpos[2]);
  const Mat3 rot =
      Eigen::Quaterniond(qpos[3], qpos[4], qpos[5], qpos[6]).normalized().toRotationMatrix();
  const Vec3 com_offset = rot * vec(model.bodies[0].com);
  const Vec3 omega = rot * Vec3(qvel[3], qvel[4], qvel[5]);
  mb.setBasePos(bt_vec(origin + com_offset));
  mb.setWorldToBaseRot(bt_quat((rot * layout.principal[0]).transpose()));
  mb.setBaseVel(bt_vec(Vec3(qvel[0], qvel[1], qvel[2]) + omega.cross(com_offset)));
  mb.setBaseOmega(bt_vec(omega));
  for (int j = 0; j < kHumanoidJoints; ++j) {
    mb.setJointPos(layout.joint_link[j], btScalar(qpos[7 + j]));
    mb.setJointVel(layout.joint_link[j], btScalar(qvel[6 + j]));
  }

  // Colliders, ground, joint limits.
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const int link = layout.body_link[b];
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
    collider->setCollisionShape(world_->shapes[b].get());
    collider->setFriction(btScalar(model.friction));
    collider->setRestitution(0);
    collider->setUserIndex(b);
    collider->setActivationState(DISABLE_DEACTIVATION);
    if (link < 0) {
      mb.setBaseCollider(collider.get());
    } else {
      mb.getLink(link).m_collider = collider.get();
    }
    p.colliders[b] = std::move(collider);
  }
  mb.updateCollisionObjectWorldTransforms(world_->scratch_rot, world_->scratch_pos);
  p.world.addMultiBody(&mb);
  for (int b = 0; b < kHumanoidBodies; ++b)
    p.world.addCollisionObject(p.colliders[b].get(), 1 << (b + 1), layout.collision_mask[b]);
  p.ground.setCollisionShape(&world_->ground);
  p.ground.setFriction(1);  // Bullet multiplies: body friction * 1 = MuJoCo's max(body, floor)
  p.ground.setRestitution(0);
  p.ground.setUserIndex(-1);
  p.world.addCollisionObject(&p.ground, kGroundGroup, ~kGroundGroup);
  for (int j = 0; j < kHumanoidJoints; ++j) {
    p.limits[j] =
        std::make_unique<JointLimit>(&mb, layout.joint_link[j], btScalar(model.joints[j].lower),
                                     btScalar(model.joints[j].upper));
    p.world.addMultiBodyConstraint(p.limits[j].get());
  }
  p.world.setGravity(btVector3(0, 0, btScalar(-model.gravity)));
  btContactSolverInfo& info = p.world.getSolverInfo();
  info.m_numIterations = model.solver_iterations;
  // Two friction rows per contact, each bounded by friction * normal impulse on its own: a
  // pyramid, as MuJoCo's default cone for condim 3 (Bullet's implicit cone is also slower).
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
  actuator_forces_.fill(0);
}

void Humanoid::step(const double* ctrl) {
  const HumanoidModel& model = *model_;
  const Layout& layout = world_->layout;
  World::Physics& p = *world_->physics;
  btMultiBody& mb = *p.body;
  for (int j = 0; j < kHumanoidJoints; ++j)
    actuator_forces_[j] =
        model.joints[j].gear * std::clamp(ctrl[j], -model.ctrl_limit, model.ctrl_limit);
  for (int s = 0; s < model.frame_skip; ++s) {
    for (int j = 0; j < kHumanoidJoints; ++j) {
      const HumanoidJoint& joint = model.joints[j];
      const int link = layout.joint_link[j];
      const double tau = actuator_forces_[j] - joint.stiffness * mb.getJointPos(link) -
                         joint.damping * mb.getJointVel(link);
      mb.addJointTorque(link, btScalar(tau));
    }
    p.world.stepSimulation(btScalar(model.timestep), 0, btScalar(model.timestep));
  }
}

void Humanoid::get_qpos(double* qpos) const {
  const btMultiBody& mb = *world_->physics->body;
  std::array<double, 3 * kHumanoidBodies> pos;
  std::array<double, 4 * kHumanoidBodies> quat;
  get_body_frames(pos.data(), quat.data());
  std::copy_n(pos.data(), 3, qpos);
  std::copy_n(quat.data(), 4, qpos + 3);
  for (int j = 0; j < kHumanoidJoints; ++j)
    qpos[7 + j] = mb.getJointPos(world_->layout.joint_link[j]);
}

void Humanoid::get_qvel(double* qvel) const {
  const btMultiBody& mb = *world_->physics->body;
  const btTransform link = world_->link_transform(0);
  const Mat3 rot = eig(link.getBasis()) * world_->layout.principal[0].transpose();
  const Vec3 omega = eig(mb.getBaseOmega());
  const Vec3 origin = eig(link.getOrigin()) - rot * vec(model_->bodies[0].com);
  const Vec3 vel = eig(mb.getBaseVel()) + omega.cross(origin - eig(link.getOrigin()));
  const Vec3 omega_local = rot.transpose() * omega;
  for (int i = 0; i < 3; ++i) {
    qvel[i] = vel[i];
    qvel[3 + i] = omega_local[i];
  }
  for (int j = 0; j < kHumanoidJoints; ++j)
    qvel[6 + j] = mb.getJointVel(world_->layout.joint_link[j]);
}

void Humanoid::get_body_frames(double* pos, double* quat) const {
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const btTransform link = world_->link_transform(b);
    const Mat3 rot = eig(link.getBasis()) * world_->layout.principal[b].transpose();
    const Vec3 origin = eig(link.getOrigin()) - rot * vec(model_->bodies[b].com);
    Eigen::Quaterniond q(rot);
    if (q.w() < 0) q.coeffs() *= -1;  // MuJoCo's sign convention: w >= 0 at the start pose
    for (int i = 0; i < 3; ++i) pos[3 * b + i] = origin[i];
    quat[4 * b] = q.w();
    quat[4 * b + 1] = q.x();
    quat[4 * b + 2] = q.y();
    quat[4 * b + 3] = q.z();
  }
}

void Humanoid::get_com(double* pos, double* vel) const {
  const btMultiBody& mb = *world_->physics->body;
  mb.compTreeLinkVelocities(&world_->link_omega[0], &world_->link_vel[0]);
  Vec3 moment = Vec3::Zero(), momentum = Vec3::Zero();
  double mass = 0;
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const btTransform link = world_->link_transform(b);
    const double m = model_->bodies[b].mass;
    moment += m * eig(link.getOrigin());
    momentum += m * eig(link.getBasis() * world_->link_vel[world_->layout.body_link[b] + 1]);
    mass += m;
  }
  for (int i = 0; i < 3; ++i) {
    pos[i] = moment[i] / mass;
    vel[i] = momentum[i] / mass;
  }
}

void Humanoid::get_actuator_forces(double* tau) const {
  std::copy(actuator_forces_.begin(), actuator_forces_.end(), tau);
}

void Humanoid::get_body_inertias(double* cinert) const {
  double com[3], vel[3];
  get_com(com, vel);
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const HumanoidBody& body = model_->bodies[b];
    const btTransform link = world_->link_transform(b);
    const Mat3 rot = eig(link.getBasis()) * world_->layout.principal[b].transpose();
    const Vec3 d = eig(link.getOrigin()) - Vec3(com[0], com[1], com[2]);
    const Mat3 inertia = rot * tensor(body.inertia) * rot.transpose() + shift(body.mass, d);
    double* out = cinert + 10 * b;
    out[0] = inertia(0, 0);
    out[1] = inertia(1, 1);
    out[2] = inertia(2, 2);
    out[3] = inertia(0, 1);
    out[4] = inertia(0, 2);
    out[5] = inertia(1, 2);
    for (int i = 0; i < 3; ++i) out[6 + i] = body.mass * d[i];
    out[9] = body.mass;
  }
}

void Humanoid::get_body_velocities(double* cvel) const {
  double com[3], com_vel[3];
  get_com(com, com_vel);  // also fills link_omega / link_vel
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const btTransform link = world_->link_transform(b);
    const int index = world_->layout.body_link[b] + 1;
    const Vec3 omega = eig(link.getBasis() * world_->link_omega[index]);
    const Vec3 vel = eig(link.getBasis() * world_->link_vel[index]);
    const Vec3 at_com = vel + omega.cross(Vec3(com[0], com[1], com[2]) - eig(link.getOrigin()));
    for (int i = 0; i < 3; ++i) {
      cvel[6 * b + i] = omega[i];
      cvel[6 * b + 3 + i] = at_com[i];
    }
  }
}

void Humanoid::get_contact_forces(double* cfrc) const {
  std::fill_n(cfrc, 6 * kHumanoidBodies, 0.0);
  double com[3], vel[3];
  get_com(com, vel);
  const Vec3 c(com[0], com[1], com[2]);
  const btCollisionDispatcher& dispatcher = world_->physics->dispatcher;
  auto add = [&](int b, const Vec3& force, const Vec3& point) {
    if (b < 0) return;
    const Vec3 torque = (point - c).cross(force);
    for (int i = 0; i < 3; ++i) {
      cfrc[6 * b + i] += torque[i];
      cfrc[6 * b + 3 + i] += force[i];
    }
  };
  for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(i);
    const int a = manifold->getBody0()->getUserIndex();
    const int b = manifold->getBody1()->getUserIndex();
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& pt = manifold->getContactPoint(k);
      // Impulse on body 0; the normal points from body 1 to body 0.
      const btVector3 impulse = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      const Vec3 force = eig(impulse) / model_->timestep;
      const Vec3 point = eig((pt.getPositionWorldOnA() + pt.getPositionWorldOnB()) * btScalar(0.5));
      add(a, force, point);
      add(b, -force, point);
    }
  }
}

double Humanoid::min_clearance() const {
  double lowest = std::numeric_limits<double>::infinity();
  for (int b = 0; b < kHumanoidBodies; ++b) {
    const HumanoidBody& body = model_->bodies[b];
    const btTransform link = world_->link_transform(b);
    const Mat3 rot = eig(link.getBasis()) * world_->layout.principal[b].transpose();
    const Vec3 origin = eig(link.getOrigin()) - rot * vec(body.com);
    for (int g = 0; g < body.geom_count; ++g) {
      const HumanoidGeom& geom = body.geoms[g];
      const double z =
          std::min((origin + rot * vec(geom.from)).z(), (origin + rot * vec(geom.to)).z());
      lowest = std::min(lowest, z - geom.radius);
    }
  }
  return lowest;
}

}  // namespace ocean::sim
