#include "ptnsb/plant/box2d_plant.hpp"

#include <box2d/b2_body.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_fixture.h>

#include "ptnsb/plant/contact_listener.hpp"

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
    body_def.fixedRotation = true;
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

Box2DPlant::Box2DPlant(const Model& model, const PlantDef& def)
    : def_(def), world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  // A body that Box2D puts to sleep has its velocity zeroed after the step; the controller sets
  // velocities every step, so sleeping would only add a one-step lag on slow followers.
  world_->SetAllowSleeping(false);
  bodies_ = create_follower_bodies(*world_, model, def_);
}

void Box2DPlant::step(double dt) {
  world_->Step(static_cast<float>(dt), def_.velocity_iterations, def_.position_iterations);
}

}  // namespace ptnsb
