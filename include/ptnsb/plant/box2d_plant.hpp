#pragma once
/// Box2D as the plant (1): circular dynamic bodies whose velocity the closed loop sets each step,
/// and Box2D's own contact reports as the collision check that does not trust the controller.
/// Box2D's step timers are ptnsb's, reading 0 (src/plant/box2d_timer.cpp): b2World's profile is
/// all zeros in any program that links this layer.
#include <box2d/b2_world.h>

#include <memory>
#include <utility>
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/plant/contact_listener.hpp"
#include "ptnsb/sim/plant.hpp"

namespace ptnsb {

/// Definition of the Box2D side of a run, with the defaults ptnsb uses.
struct PlantDef {
  int velocity_iterations = 8;
  int position_iterations = 3;
  double density = 1.0;
  double friction = 0.0;
  double restitution = 0.0;
};

/// Creates one dynamic body per follower in `world`: a circle fixture of radius r_i at p_i(t0),
/// no damping; fixed rotation for a point robot, its heading theta_i(t0) as the body's angle for
/// one that turns; user data left untouched. Returns them in follower order.
std::vector<b2Body*> create_follower_bodies(b2World& world, const Model& model,
                                            const PlantDef& def = {});

/// Creates one static body holding every obstacle of `model` in `world` as fixtures (a circle, a
/// two-sided edge, or a polygon cut into pieces of at most b2_maxPolygonVertices); returns each
/// fixture with the index of its obstacle.
std::vector<std::pair<b2Fixture*, int>> create_obstacle_fixtures(b2World& world, const Model& model,
                                                                 const PlantDef& def = {});

/// The followers as bodies of a b2World. Positions are read from Box2D (it is the integrator,
/// in float); velocities are set with SetLinearVelocity.
class Box2DPlant : public Plant {
 public:
  /// A zero-gravity world of its own with one body per follower of `model`, one static body with
  /// the obstacles, and a contact listener on it: what `ptnsb run` uses.
  explicit Box2DPlant(const Model& model, const PlantDef& def = {});
  /// Bodies of a world that someone else owns (FormationPlugin): no listener is installed (the
  /// world's own stays), so contacts() is empty; step() steps that world.
  Box2DPlant(b2World& world, std::vector<b2Body*> bodies, const PlantDef& def = {});

  b2World& world() { return *world_; }
  const std::vector<b2Body*>& bodies() const { return bodies_; }

  int follower_count() const override { return static_cast<int>(bodies_.size()); }
  void read_positions(std::span<Vec2> out) const override;
  void set_velocities(std::span<const Vec2> velocity) override;
  /// The bodies' angles (float in Box2D).
  bool turns_bodies() const override { return true; }
  void read_headings(std::span<double> out) const override;
  /// SetAngularVelocity; a body of fixed rotation (a point robot) must get 0.
  void set_angular_velocities(std::span<const double> angular_velocity) override;
  /// World::Step(dt) with the definition's iteration counts; then the angle of every body that
  /// turns is brought back within [-pi, pi] when it left it (docs/robots.md).
  void step(double dt, long step, double time) override;
  std::span<const ContactEvent> contacts() const override;
  /// b2_maxTranslation: Box2D clips a larger move per step silently.
  double max_translation_per_step() const override { return kMaxTranslationPerStep; }
  /// b2_maxRotation: Box2D clips a larger turn per step silently.
  double max_rotation_per_step() const override { return kMaxRotationPerStep; }

 private:
  PlantDef def_;
  std::unique_ptr<b2World> owned_world_;
  b2World* world_ = nullptr;
  std::vector<b2Body*> bodies_;
  std::unique_ptr<ContactListener> listener_;
  bool turning_ = false;  // some body turns (a robot that turns): its angle is wrapped
};

}  // namespace ptnsb
