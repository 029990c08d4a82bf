#include "sim/point_robot.h"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

namespace ocean::sim {
namespace {

// After a hit the robot is put this far off the contact, along the obstacle's normal, so that the
// next sweep does not start in contact (Box2D's shape cast reports no hit from an initial overlap).
constexpr double kSkin = b2_linearSlop;

// The earliest hit of the robot's disc swept by a translation, over all fixtures whose bounding
// boxes overlap the sweep (sensors and the robot's own fixture excluded).
class SweepQuery final : public b2QueryCallback {
 public:
  SweepQuery(const b2Fixture* robot, b2Vec2 start, b2Vec2 translation)
      : robot_(robot), translation_(translation) {
    robot_proxy_.Set(robot->GetShape(), 0);
    start_.Set(start, 0);
  }

  bool ReportFixture(b2Fixture* fixture) override {
    if (fixture == robot_ || fixture->IsSensor()) return true;
    const b2Shape* shape = fixture->GetShape();
    for (int32 child = 0; child < shape->GetChildCount(); ++child) {
      b2ShapeCastInput input;
      input.proxyA.Set(shape, child);
      input.proxyB = robot_proxy_;
      input.transformA = fixture->GetBody()->GetTransform();
      input.transformB = start_;
      input.translationB = translation_;
      b2ShapeCastOutput output;
      if (b2ShapeCast(&output, &input) && output.lambda < fraction) {
        fraction = output.lambda;
        normal = output.normal;
        hit = true;
      }
    }
    return true;
  }

  bool hit = false;     // whether any fixture is in the way
  float fraction = 1;   // fraction of the translation before the first contact
  b2Vec2 normal{0, 0};  // obstacle's surface normal at that contact, towards the robot

 private:
  const b2Fixture* robot_;
  b2DistanceProxy robot_proxy_;
  b2Transform start_;
  b2Vec2 translation_;
};

}  // namespace

nlohmann::json describe(const PointRobotModel& model) {
  return {{"robot", "point-robot"}, {"engine", "box2d"},     {"max_step", model.max_step},
          {"radius", model.radius}, {"start", model.start},  {"max_slides", model.max_slides},
          {"qpos", {"x", "y"}},     {"action", {"dx", "dy"}}};
}

PointRobot::PointRobot(const PointRobotModel& model)
    : model_(&model), world_(std::make_unique<b2World>(b2Vec2(0, 0))) {
  b2BodyDef def;
  def.type = b2_kinematicBody;
  body_ = world_->CreateBody(&def);
  b2CircleShape disc;
  disc.m_radius = static_cast<float>(model.radius);
  body_->CreateFixture(&disc, 0);
  reset(model.start.data());
}

PointRobot::~PointRobot() = default;

void PointRobot::reset(const double* position) {
  position_ = {position[0], position[1]};
  place_body();
}

void PointRobot::step(const double* action) {
  const double limit = model_->max_step;
  double move[2] = {std::clamp(action[0], -limit, limit), std::clamp(action[1], -limit, limit)};
  const b2Fixture* robot = body_->GetFixtureList();
  const double reach = model_->radius + b2_polygonRadius + kSkin;
  for (int slide = 0; slide <= model_->max_slides; ++slide) {
    const b2Vec2 start(static_cast<float>(position_[0]), static_cast<float>(position_[1]));
    const b2Vec2 translation(static_cast<float>(move[0]), static_cast<float>(move[1]));
    SweepQuery query(robot, start, translation);
    b2AABB box;
    box.lowerBound = b2Vec2(static_cast<float>(std::min(0.0, move[0]) - reach),
                            static_cast<float>(std::min(0.0, move[1]) - reach)) +
                     start;
    box.upperBound = b2Vec2(static_cast<float>(std::max(0.0, move[0]) + reach),
                            static_cast<float>(std::max(0.0, move[1]) + reach)) +
                     start;
    world_->QueryAABB(&query, box);
    if (!query.hit) {
      position_[0] += move[0];  // the open-plane step, exactly s + clip(a)
      position_[1] += move[1];
      break;
    }
    // Move to the contact, step off it by the skin, and keep the tangential part of the rest.
    const double t = query.fraction, nx = query.normal.x, ny = query.normal.y;
    position_[0] += t * move[0] + kSkin * nx;
    position_[1] += t * move[1] + kSkin * ny;
    const double rest[2] = {(1 - t) * move[0], (1 - t) * move[1]};
    const double into = rest[0] * nx + rest[1] * ny;
    move[0] = rest[0] - into * nx;
    move[1] = rest[1] - into * ny;
  }
  place_body();
}

void PointRobot::place_body() {
  body_->SetTransform(b2Vec2(static_cast<float>(position_[0]), static_cast<float>(position_[1])),
                      0);
  // A zero-length step lets the broad-phase take in the body's new place (it would otherwise
  // queue every move until the next step, growing its buffer); it moves nothing.
  world_->Step(0, 0, 0);
}

b2Body* PointRobot::add_box(double x, double y, double hx, double hy) {
  b2BodyDef def;
  def.position = b2Vec2(static_cast<float>(x), static_cast<float>(y));
  b2Body* body = world_->CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(hx), static_cast<float>(hy));
  body->CreateFixture(&box, 0);
  return body;
}

}  // namespace ocean::sim
