#include "ptnsb/plant/formation_plugin.hpp"

#include <box2d/b2_circle_shape.h>
#include <box2d/b2_fixture.h>

#include <cstring>
#include <stdexcept>

#include "ptnsb/model/compile.hpp"

namespace ptnsb {
namespace {

double circle_radius(const b2Body* body, std::size_t i) {
  const b2Fixture* fixture = body->GetFixtureList();
  if (fixture == nullptr || fixture->GetType() != b2Shape::e_circle) {
    throw std::invalid_argument("FormationDef.bodies[" + std::to_string(i) +
                                "]: expected a body whose first fixture is a b2CircleShape");
  }
  return fixture->GetShape()->m_radius;
}

// compile() names elements as a scene does; a plug-in user wrote FormationDef fields.
std::string field_of(const std::string& path) {
  for (auto [scene, field] : {std::pair{"parameters.", "params."},
                              {"followers[", "bodies["},
                              {"graph.edges[", "edges["},
                              {"time.dt", "dt"},
                              {"leader.start", "leader_start"},
                              {"obstacles[", "obstacles["}}) {
    if (path.starts_with(scene)) {
      return "FormationDef." + std::string(field) + path.substr(std::strlen(scene));
    }
  }
  return "FormationDef: " + path;
}

Model model_from_def(const FormationDef& def) {
  const std::size_t n = def.bodies.size();
  if (n == 0) throw std::invalid_argument("FormationDef.bodies: expected at least one body");
  if (def.offsets.size() != n) {
    throw std::invalid_argument("FormationDef.offsets: expected one offset per body (" +
                                std::to_string(n) + "), got " + std::to_string(def.offsets.size()));
  }
  if (!def.initial_estimates.empty() && def.initial_estimates.size() != n) {
    throw std::invalid_argument("FormationDef.initial_estimates: expected none or one per body");
  }
  ModelDef m;
  m.name = "plugin";
  m.source = "<FormationDef>";
  m.params = def.params;
  m.dt = def.dt;
  m.duration = 0;  // the world's owner decides how long to step
  m.leader_start = def.leader_start;
  m.edges = def.edges;
  m.obstacles = def.obstacles;
  for (std::size_t i = 0; i < n; ++i) {
    if (def.bodies[i] == nullptr) {
      throw std::invalid_argument("FormationDef.bodies[" + std::to_string(i) + "] is null");
    }
    Follower f;
    f.name = i < def.names.size() ? def.names[i] : std::to_string(i + 1);
    const b2Vec2 p = def.bodies[i]->GetPosition();
    f.start = Vec2(p.x, p.y);
    f.offset = def.offsets[i];
    f.radius = circle_radius(def.bodies[i], i);
    if (def.params.robot != RobotModel::point) {
      // A robot that turns (docs/robots.md): its heading is the body's angle, and the body must
      // be free to rotate, since the plug-in sets its angular velocity.
      if (def.bodies[i]->IsFixedRotation()) {
        throw std::invalid_argument("FormationDef.bodies[" + std::to_string(i) +
                                    "]: params.robot turns, so the body must rotate (expected "
                                    "fixedRotation false)");
      }
      // Box2D turns a body about its centre of mass: that must be the circle's centre, the axle
      // point, or turning would move it.
      const b2Body* body = def.bodies[i];
      const auto* circle = static_cast<const b2CircleShape*>(body->GetFixtureList()->GetShape());
      if (body->GetLocalCenter().LengthSquared() > 0 || circle->m_p.LengthSquared() > 0) {
        throw std::invalid_argument(
            "FormationDef.bodies[" + std::to_string(i) +
            "]: params.robot turns, so the circle and the centre of mass must be at the body's "
            "origin (the axle point the body turns about)");
      }
      f.robot_def.heading = body->GetAngle();
    }
    if (!def.initial_estimates.empty()) f.initial_estimate = def.initial_estimates[i];
    m.followers.push_back(std::move(f));
  }
  try {
    return compile(std::move(m));
  } catch (const ModelError& error) {
    throw ModelError(field_of(error.path()), error.expected(), error.got());
  }
}

}  // namespace

FormationPlugin::FormationPlugin(const FormationDef& def)
    : model_(model_from_def(def)), plant_(*def.bodies.front()->GetWorld(), def.bodies) {
  if (def.threads < 0) throw std::invalid_argument("FormationDef.threads: expected >= 0");
  if (def.create_obstacle_bodies) {
    obstacle_fixtures_ = create_obstacle_fixtures(plant_.world(), model_);
  }
  stepper_ = std::make_unique<Stepper>(model_, plant_, def.threads);
}

std::span<const FollowerCommand> FormationPlugin::before_step(
    const Vec2& leader_position, std::span<const Vec2> extra_velocity) {
  if (stepping_) {
    throw std::logic_error(
        "FormationPlugin::before_step: the previous before_step() had no after_step(); call "
        "after_step() right after each World::Step");
  }
  if (!extra_velocity.empty() && extra_velocity.size() != plant_.bodies().size()) {
    throw std::invalid_argument(
        "FormationPlugin::before_step: expected no extra velocity or one per body");
  }
  if (!leader_position.allFinite()) {
    throw std::invalid_argument("FormationPlugin::before_step: non-finite leader position");
  }
  stepper_->set_leader_position(leader_position);
  if (const std::string error = stepper_->prepare(Vec2::Zero(), extra_velocity); !error.empty()) {
    throw std::invalid_argument("FormationPlugin::before_step: " + error);
  }
  stepping_ = true;
  return stepper_->commands();
}

void FormationPlugin::after_step() {
  if (!stepping_) {
    throw std::logic_error("FormationPlugin::after_step: expected before_step() first");
  }
  stepper_->commit();
  stepping_ = false;
}

}  // namespace ptnsb
