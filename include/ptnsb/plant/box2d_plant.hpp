#pragma once
/// Box2D as the plant (1): circular dynamic bodies whose velocity the controller sets each step.
#include <box2d/b2_world.h>

#include <memory>
#include <vector>

#include "ptnsb/model/model.hpp"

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
/// fixed rotation, no damping; user data left untouched. Returns them in follower order.
std::vector<b2Body*> create_follower_bodies(b2World& world, const Model& model,
                                            const PlantDef& def = {});

/// A zero-gravity world owning the follower bodies of `model`: what the `ptnsb` program uses.
class Box2DPlant {
 public:
  explicit Box2DPlant(const Model& model, const PlantDef& def = {});
  b2World& world() { return *world_; }
  const std::vector<b2Body*>& bodies() const { return bodies_; }
  /// World::Step(dt) with the definition's iteration counts.
  void step(double dt);

 private:
  PlantDef def_;
  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> bodies_;
};

}  // namespace ptnsb
