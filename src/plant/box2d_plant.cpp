#include "ptnsb/plant/box2d_plant.hpp"

#include <box2d/b2_body.h>

#include <box2d/b2_circle_shape.h>
#include <box2d/b2_common.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_polygon_shape.h>
#include <cmath>

#include "plant/box2d_timer.hpp"

namespace ptnsb {

std::vector<b2Body*> create_follower_bodies(b2World& world, const Model& model,
                                            const PlantDef& def) {
  std::vector<b2Body*> bodies;
  bodies.reserve(model.followers.size());
  for (int i = 0; i < model.follower_count(); ++i) {
    const Follower& f = model.followers[i];
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position.Set(static_cast<float>(f.start.x()), static_cast<float>(f.start.y()));
    // A robot that turns is a body that rotates about its axle point p_i (the circle's centre);
    // frictionless contacts never spin it, so its angle changes only as the loop sets omega_i.
    body_def.fixedRotation = !f.robot.turns();
    body_def.angle = static_cast<float>(f.robot.heading);
    body_def.linearDamping = 0;
    body_def.bullet = false;
    b2Body* body = world.CreateBody(&body_def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(f.radius);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.density = static_cast<float>(def.density);
    fixture.friction = static_cast<float>(def.friction);
    fixture.restitution = static_cast<float>(def.restitution);
    body->CreateFixture(&fixture);
    bodies.push_back(body);
  }
  return bodies;
}

std::vector<std::pair<b2Fixture*, int>> create_obstacle_fixtures(b2World& world, const Model& model,
                                                                 const PlantDef& def) {
  std::vector<std::pair<b2Fixture*, int>> fixtures;
  if (model.obstacles.empty()) return fixtures;
  // One static body for them all: Box2D walks every body at every step, so 10k static bodies
  // would cost as much as the followers; fixtures of one body cost nothing until touched.
  b2BodyDef body_def;
  body_def.type = b2_staticBody;
  b2Body* body = world.CreateBody(&body_def);
  auto vec = [](const Vec2& v) {
    return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
  };
  b2FixtureDef fixture;
  fixture.friction = static_cast<float>(def.friction);
  fixture.restitution = static_cast<float>(def.restitution);
  for (int k = 0; k < static_cast<int>(model.obstacles.size()); ++k) {
    const Obstacle& o = model.obstacles[k];
    switch (o.shape) {
      case ObstacleShape::circle: {
        b2CircleShape circle;
        circle.m_p = vec(o.center);
        circle.m_radius = static_cast<float>(o.radius);
        fixture.shape = &circle;
        fixtures.emplace_back(body->CreateFixture(&fixture), k);
        break;
      }
      case ObstacleShape::segment: {
        b2EdgeShape edge;
        edge.SetTwoSided(vec(o.points[0]), vec(o.points[1]));
        fixture.shape = &edge;
        fixtures.emplace_back(body->CreateFixture(&fixture), k);
        break;
      }
      case ObstacleShape::polygon: {
        // Box2D's polygons have at most b2_maxPolygonVertices: a longer convex outline is cut
        // into a fan of convex pieces sharing vertex 0, one fixture each.
        const std::size_t n = o.points.size();
        const std::size_t piece = b2_maxPolygonVertices;
        for (std::size_t first = 1; first + 1 < n; first += piece - 2) {
          b2Vec2 v[b2_maxPolygonVertices];
          int count = 0;
          v[count++] = vec(o.points[0]);
          for (std::size_t q = first; q < n && count < static_cast<int>(piece); ++q) {
            v[count++] = vec(o.points[q]);
          }
          b2PolygonShape polygon;
          polygon.Set(v, count);
          fixture.shape = &polygon;
          fixtures.emplace_back(body->CreateFixture(&fixture), k);
        }
        break;
      }
    }
  }
  return fixtures;
}

static_assert(static_cast<float>(kPolygonSkin) == b2_polygonRadius,
              "kPolygonSkin must state Box2D's b2_polygonRadius (a float)");
static_assert(kMaxTranslationPerStep == b2_maxTranslation,
              "kMaxTranslationPerStep must state Box2D's b2_maxTranslation");
static_assert(static_cast<float>(kMaxRotationPerStep) == static_cast<float>(b2_maxRotation),
              "kMaxRotationPerStep must state Box2D's b2_maxRotation");

Box2DPlant::Box2DPlant(const Model& model, const PlantDef& def)
    : def_(def), owned_world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  world_ = owned_world_.get();
  // Box2D's step timers are ptnsb's, reading 0 (box2d_timer.cpp); naming them links them in.
  static_cast<void>(box2d_timers_read_zero());
  // A body that Box2D puts to sleep has its velocity zeroed after the step; the controller sets
  // velocities every step, so sleeping would only add a one-step lag on slow followers.
  world_->SetAllowSleeping(false);
  bodies_ = create_follower_bodies(*world_, model, def_);
  turning_ = model.has_turning_robots();
  listener_ =
      std::make_unique<ContactListener>(bodies_, create_obstacle_fixtures(*world_, model, def_));
  world_->SetContactListener(listener_.get());
}

Box2DPlant::Box2DPlant(b2World& world, std::vector<b2Body*> bodies, const PlantDef& def)
    : def_(def), world_(&world), bodies_(std::move(bodies)) {}

void Box2DPlant::read_positions(std::span<Vec2> out) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const b2Vec2 p = bodies_[i]->GetPosition();
    out[i] = Vec2(p.x, p.y);
  }
}

void Box2DPlant::set_velocities(std::span<const Vec2> velocity) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i]->SetLinearVelocity(
        b2Vec2(static_cast<float>(velocity[i].x()), static_cast<float>(velocity[i].y())));
  }
}

void Box2DPlant::read_headings(std::span<double> out) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) out[i] = bodies_[i]->GetAngle();
}

void Box2DPlant::set_angular_velocities(std::span<const double> angular_velocity) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    bodies_[i]->SetAngularVelocity(static_cast<float>(angular_velocity[i]));
  }
}

void Box2DPlant::step(double dt, long step, double time) {
  if (listener_) listener_->set_step(step, time);
  world_->Step(static_cast<float>(dt), def_.velocity_iterations, def_.position_iterations);
  if (!turning_) return;
  // Box2D adds omega dt to a float angle that it never wraps: after a few hundred turns each
  // step's increment would be rounded to a sizeable share of itself, a disturbance the safety
  // layer does not bound. The angle is kept within a turn of zero instead.
  for (b2Body* body : bodies_) {
    const float angle = body->GetAngle();
    if (body->IsFixedRotation() || std::abs(angle) <= b2_pi) continue;
    body->SetTransform(body->GetPosition(), std::remainder(angle, 2 * b2_pi));
  }
}

std::span<const ContactEvent> Box2DPlant::contacts() const {
  if (!listener_) return {};
  return listener_->events();
}

}  // namespace ptnsb
