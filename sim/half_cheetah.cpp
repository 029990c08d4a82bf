#include "sim/half_cheetah.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ocean::sim {
namespace {

// gym's model: capsules of radius 0.046 m, density 1000 kg / m^3, total mass set to 14 kg.
constexpr double kRadius = 0.046;
constexpr double kDensity = 1000;
constexpr double kTotalMass = 14;
constexpr double kArmature = 0.1;

// Collision categories: links collide with the ground only (gym's contype 1 / conaffinity 0 on
// the links, conaffinity 1 on the floor), so a link never touches another link.
constexpr uint16 kGroundCategory = 0x0001;
constexpr uint16 kLinkCategory = 0x0002;

// The ground is a box whose top face is the plane z = 0 where the links rest. Box2D keeps a
// resting contact at a separation of -b2_linearSlop between the shapes' skins, and the box has a
// skin of b2_polygonRadius, so its core top is lowered by the difference to rest capsules at z = 0.
constexpr float kGroundHalfLength = 10000;  // m
constexpr float kGroundHalfHeight = 1;      // m
constexpr float kGroundTop = -(b2_polygonRadius - b2_linearSlop);

// MuJoCo's capsule placed by pos (x, z), an axis-angle rotation about y and a half-length: the
// capsule axis is the frame's z axis turned by angle about y, i.e. (sin angle, cos angle).
Capsule capsule_at(double x, double z, double angle, double half_length) {
  const double dx = half_length * std::sin(angle), dz = half_length * std::cos(angle);
  return {{x - dx, z - dz}, {x + dx, z + dz}, kRadius};
}

double capsule_length(const Capsule& c) {
  return std::hypot(c.b[0] - c.a[0], c.b[1] - c.a[1]);
}

// Volume of the 3-D capsule: cylinder pi r^2 L plus a sphere 4/3 pi r^3, m^3.
double capsule_volume(const Capsule& c) {
  return std::numbers::pi * c.radius * c.radius * (capsule_length(c) + 4 * c.radius / 3);
}

// Rotational inertia of a 3-D capsule of mass m about an axis through its centre, perpendicular to
// its axis (MuJoCo's formula: the cylinder plus two hemispheres moved along the axis), kg m^2.
double capsule_inertia(const Capsule& c, double mass) {
  const double r = c.radius, h = capsule_length(c);
  const double sphere_mass = mass * 4 * r / (4 * r + 3 * h);
  const double cylinder_mass = mass - sphere_mass;
  return cylinder_mass * (3 * r * r + h * h) / 12 + sphere_mass * 2 * r * r / 5 +
         sphere_mass * h * (3 * r + 2 * h) / 8;
}

// Sets a link's mass, centre of mass and inertia from its capsules at density kDensity.
void set_mass_from_geoms(CheetahLink& link) {
  double mass = 0, com[2] = {0, 0};
  for (int g = 0; g < link.geom_count; ++g) {
    const Capsule& c = link.geoms[g];
    const double m = kDensity * capsule_volume(c);
    mass += m;
    com[0] += m * 0.5 * (c.a[0] + c.b[0]);
    com[1] += m * 0.5 * (c.a[1] + c.b[1]);
  }
  com[0] /= mass;
  com[1] /= mass;
  double inertia = 0;  // parallel axis theorem, about the link's centre of mass
  for (int g = 0; g < link.geom_count; ++g) {
    const Capsule& c = link.geoms[g];
    const double m = kDensity * capsule_volume(c);
    const double dx = 0.5 * (c.a[0] + c.b[0]) - com[0], dz = 0.5 * (c.a[1] + c.b[1]) - com[1];
    inertia += capsule_inertia(c, m) + m * (dx * dx + dz * dz);
  }
  link.mass = mass;
  link.com = {com[0], com[1]};
  link.inertia = inertia;
}

CheetahLink hinge_link(std::string_view name, int parent, std::array<double, 2> pos, Capsule geom,
                       std::array<double, 2> range, double stiffness, double damping, double gear) {
  CheetahLink link;
  link.name = name;
  link.parent = parent;
  link.pos = pos;
  link.geoms[0] = geom;
  link.geom_count = 1;
  link.range = range;
  link.stiffness = stiffness;
  link.damping = damping;
  link.armature = kArmature;
  link.gear = gear;
  return link;
}

b2Vec2 to_b2(double x, double z) {
  return b2Vec2(static_cast<float>(x), static_cast<float>(z));
}

// Rotates the link-frame vector (x, z) by the Box2D angle.
std::array<double, 2> rotate(double angle, const std::array<double, 2>& v) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1]};
}

// Adds a capsule to a body as one fixture: a two-sided edge (the capsule's axis) with the capsule's
// radius as its skin, which Box2D's edge collision honours exactly.
void add_capsule(b2Body* body, const Capsule& c, const b2Filter& filter, float friction) {
  b2EdgeShape axis;
  axis.SetTwoSided(to_b2(c.a[0], c.a[1]), to_b2(c.b[0], c.b[1]));
  axis.m_radius = static_cast<float>(c.radius);
  b2FixtureDef def;
  def.shape = &axis;
  def.density = 0;  // mass data are set explicitly afterwards
  def.friction = friction;
  def.filter = filter;
  body->CreateFixture(&def);
}

nlohmann::json capsule_json(const Capsule& c) {
  return {{"from", c.a}, {"to", c.b}, {"radius", c.radius}};
}

}  // namespace

CheetahModel make_cheetah_model() {
  CheetahModel model;
  CheetahLink& torso = model.links[0];
  torso.name = "torso";
  torso.pos = {0, 0.7};
  torso.geoms[0] = {{-0.5, 0}, {0.5, 0}, kRadius};
  torso.geoms[1] = capsule_at(0.6, 0.1, 0.87, 0.15);  // the head
  torso.geom_count = 2;
  // Hinge ranges (rad), stiffness (N m / rad), damping (N m s / rad) and gears (N m) from gym.
  model.links[1] = hinge_link("bthigh", 0, {-0.5, 0}, capsule_at(0.1, -0.13, -3.8, 0.145),
                              {-0.52, 1.05}, 240, 6, 120);
  model.links[2] = hinge_link("bshin", 1, {0.16, -0.25}, capsule_at(-0.14, -0.07, -2.03, 0.15),
                              {-0.785, 0.785}, 180, 4.5, 90);
  model.links[3] = hinge_link("bfoot", 2, {-0.28, -0.14}, capsule_at(0.03, -0.097, -0.27, 0.094),
                              {-0.4, 0.785}, 120, 3, 60);
  model.links[4] = hinge_link("fthigh", 0, {0.5, 0}, capsule_at(-0.07, -0.12, 0.52, 0.133),
                              {-1, 0.7}, 180, 4.5, 120);
  model.links[5] = hinge_link("fshin", 4, {-0.14, -0.24}, capsule_at(0.065, -0.09, -0.6, 0.106),
                              {-1.2, 0.87}, 120, 3, 60);
  model.links[6] = hinge_link("ffoot", 5, {0.13, -0.18}, capsule_at(0.045, -0.07, -0.6, 0.07),
                              {-0.5, 0.5}, 60, 1.5, 30);
  for (CheetahLink& link : model.links) set_mass_from_geoms(link);
  const double scale = kTotalMass / total_mass(model);  // MuJoCo's settotalmass
  for (CheetahLink& link : model.links) {
    link.mass *= scale;
    link.inertia *= scale;
  }
  return model;
}

double total_mass(const CheetahModel& model) {
  double mass = 0;
  for (const CheetahLink& link : model.links) mass += link.mass;
  return mass;
}

std::array<double, kCheetahDof> cheetah_init_qpos() {
  return {};
}

nlohmann::json describe(const CheetahModel& model) {
  nlohmann::json links = nlohmann::json::array();
  for (const CheetahLink& link : model.links) {
    nlohmann::json geoms = nlohmann::json::array();
    for (int g = 0; g < link.geom_count; ++g) geoms.push_back(capsule_json(link.geoms[g]));
    nlohmann::json j = {{"name", link.name}, {"pos", link.pos}, {"geoms", geoms},
                        {"mass", link.mass}, {"com", link.com}, {"inertia", link.inertia}};
    j["parent"] =
        link.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(model.links[link.parent].name);
    if (link.parent >= 0) {
      j["joint"] = {
          {"type", "hinge"},         {"range", link.range},       {"stiffness", link.stiffness},
          {"damping", link.damping}, {"armature", link.armature}, {"gear", link.gear}};
    } else {
      j["joint"] = {{"type", "free-planar"}, {"dofs", {"rootx", "rootz", "rooty"}}};
    }
    links.push_back(j);
  }
  return {
      {"robot", "half-cheetah"},
      {"engine", "box2d"},
      {"links", links},
      {"total_mass", total_mass(model)},
      {"timestep", model.timestep},
      {"frame_skip", model.frame_skip},
      {"gravity", model.gravity},
      {"friction", model.friction},
      {"ctrl_range", {-model.ctrl_limit, model.ctrl_limit}},
      {"velocity_iterations", model.velocity_iterations},
      {"position_iterations", model.position_iterations},
      {"qpos", {"rootx", "rootz", "rooty", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}},
      {"qvel", {"rootx", "rootz", "rooty", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}},
      {"actuators", {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}}};
}

HalfCheetah::HalfCheetah(const CheetahModel& model) : model_(&model) {
  const std::array<double, kCheetahDof> qpos = cheetah_init_qpos(), qvel{};
  build(qpos.data(), qvel.data());
}

HalfCheetah::~HalfCheetah() = default;

void HalfCheetah::reset(const double* qpos, const double* qvel) {
  build(qpos, qvel);
}

void HalfCheetah::build(const double* qpos, const double* qvel) {
  const CheetahModel& m = *model_;
  world_ = std::make_unique<b2World>(b2Vec2(0, static_cast<float>(-m.gravity)));
  // No sleeping, no continuous collision: see the header.
  world_->SetAllowSleeping(false);
  world_->SetContinuousPhysics(false);

  b2BodyDef ground_def;
  b2Body* ground = world_->CreateBody(&ground_def);
  b2PolygonShape ground_box;
  ground_box.SetAsBox(kGroundHalfLength, kGroundHalfHeight,
                      b2Vec2(0, kGroundTop - kGroundHalfHeight), 0);
  b2FixtureDef ground_fixture;
  ground_fixture.shape = &ground_box;
  ground_fixture.friction = static_cast<float>(m.friction);
  ground_fixture.filter.categoryBits = kGroundCategory;
  ground_fixture.filter.maskBits = kLinkCategory;
  ground->CreateFixture(&ground_fixture);

  b2Filter link_filter;
  link_filter.categoryBits = kLinkCategory;
  link_filter.maskBits = kGroundCategory;

  // Forward kinematics of the tree, in Box2D's frame: angle, frame origin, angular velocity and
  // frame-origin velocity of every link (parents come before children in model.links).
  std::array<double, kCheetahLinks> angle{}, omega{};
  std::array<std::array<double, 2>, kCheetahLinks> origin{}, velocity{};
  for (int i = 0; i < kCheetahLinks; ++i) {
    const CheetahLink& link = m.links[i];
    if (link.parent < 0) {
      angle[i] = -qpos[2];
      omega[i] = -qvel[2];
      origin[i] = {link.pos[0] + qpos[0], link.pos[1] + qpos[1]};
      velocity[i] = {qvel[0], qvel[1]};
    } else {
      const int p = link.parent;
      angle[i] = angle[p] - qpos[2 + i];
      omega[i] = omega[p] - qvel[2 + i];
      const std::array<double, 2> arm = rotate(angle[p], link.pos);
      origin[i] = {origin[p][0] + arm[0], origin[p][1] + arm[1]};
      velocity[i] = {velocity[p][0] - omega[p] * arm[1], velocity[p][1] + omega[p] * arm[0]};
    }
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = to_b2(origin[i][0], origin[i][1]);
    def.angle = static_cast<float>(angle[i]);
    b2Body* body = world_->CreateBody(&def);
    for (int g = 0; g < link.geom_count; ++g) {
      add_capsule(body, link.geoms[g], link_filter, static_cast<float>(m.friction));
    }
    // Box2D's inertia is about the body origin. The hinge's armature is added to the link's own
    // inertia: Box2D has no joint-space inertia, and without it the light feet under stiff
    // springs and dampers are unstable at a 0.01 s step.
    b2MassData mass;
    mass.mass = static_cast<float>(link.mass);
    mass.center = to_b2(link.com[0], link.com[1]);
    mass.I =
        static_cast<float>(link.inertia + link.armature +
                           link.mass * (link.com[0] * link.com[0] + link.com[1] * link.com[1]));
    body->SetMassData(&mass);
    // Velocities are set once the centre of mass is in place: Box2D's is that of the centre.
    const std::array<double, 2> com = rotate(angle[i], link.com);
    body->SetLinearVelocity(
        to_b2(velocity[i][0] - omega[i] * com[1], velocity[i][1] + omega[i] * com[0]));
    body->SetAngularVelocity(static_cast<float>(omega[i]));
    bodies_[i] = body;
    if (link.parent >= 0) {
      b2RevoluteJointDef joint;
      joint.bodyA = bodies_[link.parent];
      joint.bodyB = body;
      joint.localAnchorA = to_b2(link.pos[0], link.pos[1]);
      joint.localAnchorB = b2Vec2(0, 0);
      joint.referenceAngle = 0;  // all link frames are aligned at q = 0
      joint.enableLimit = true;
      joint.lowerAngle = static_cast<float>(-link.range[1]);
      joint.upperAngle = static_cast<float>(-link.range[0]);
      hinges_[i - 1] = static_cast<b2RevoluteJoint*>(world_->CreateJoint(&joint));
    }
  }
}

void HalfCheetah::step(const double* ctrl) {
  const CheetahModel& m = *model_;
  std::array<double, kCheetahHinges> actuator{};  // Box2D-frame torque of each actuator, N m
  for (int j = 0; j < kCheetahHinges; ++j) {
    actuator[j] = -m.links[j + 1].gear * std::clamp(ctrl[j], -m.ctrl_limit, m.ctrl_limit);
  }
  const float dt = static_cast<float>(m.timestep);
  for (int k = 0; k < m.frame_skip; ++k) {
    for (int j = 0; j < kCheetahHinges; ++j) {
      const CheetahLink& link = m.links[j + 1];
      b2RevoluteJoint* hinge = hinges_[j];
      const double torque = actuator[j] - link.stiffness * hinge->GetJointAngle() -
                            link.damping * hinge->GetJointSpeed();
      hinge->GetBodyB()->ApplyTorque(static_cast<float>(torque), true);
      hinge->GetBodyA()->ApplyTorque(static_cast<float>(-torque), true);
    }
    world_->Step(dt, m.velocity_iterations, m.position_iterations);
  }
}

void HalfCheetah::get_qpos(double* qpos) const {
  const b2Body* torso = bodies_[0];
  qpos[0] = torso->GetPosition().x - model_->links[0].pos[0];
  qpos[1] = torso->GetPosition().y - model_->links[0].pos[1];
  qpos[2] = -torso->GetAngle();
  for (int j = 0; j < kCheetahHinges; ++j) qpos[3 + j] = -hinges_[j]->GetJointAngle();
}

void HalfCheetah::get_qvel(double* qvel) const {
  const b2Vec2 v = bodies_[0]->GetLinearVelocityFromLocalPoint(b2Vec2(0, 0));
  qvel[0] = v.x;
  qvel[1] = v.y;
  qvel[2] = -bodies_[0]->GetAngularVelocity();
  for (int j = 0; j < kCheetahHinges; ++j) qvel[3 + j] = -hinges_[j]->GetJointSpeed();
}

void HalfCheetah::get_torso_com(double* xz) const {
  const b2Vec2 c = bodies_[0]->GetWorldCenter();
  xz[0] = c.x;
  xz[1] = c.y;
}

double HalfCheetah::min_clearance() const {
  double lowest = INFINITY;
  for (int i = 0; i < kCheetahLinks; ++i) {
    const CheetahLink& link = model_->links[i];
    const b2Transform& xf = bodies_[i]->GetTransform();
    for (int g = 0; g < link.geom_count; ++g) {
      for (const auto& end : {link.geoms[g].a, link.geoms[g].b}) {
        const b2Vec2 p = b2Mul(xf, to_b2(end[0], end[1]));
        lowest = std::min(lowest, p.y - link.geoms[g].radius);
      }
    }
  }
  return lowest;
}

}  // namespace ocean::sim
