#pragma once
/// The plant (1) with nothing but exact integration of the held velocity: p += dt v, and for a
/// robot that turns theta += dt omega (as Box2D integrates a body: the axle point on the chord).
/// No bodies, no collisions, no float positions: the reference that Box2D's results are compared
/// with, and the plant of tests that must not depend on a physics engine.
#include <vector>

#include "ptnsb/model/model.hpp"
#include "ptnsb/sim/plant.hpp"

namespace ptnsb {

class IntegratorPlant : public Plant {
 public:
  /// Followers start at their p_i(t0).
  explicit IntegratorPlant(const Model& model);
  int follower_count() const override { return static_cast<int>(position_.size()); }
  void read_positions(std::span<Vec2> out) const override;
  void set_velocities(std::span<const Vec2> velocity) override;
  bool turns_bodies() const override { return true; }
  void read_headings(std::span<double> out) const override;
  void set_angular_velocities(std::span<const double> angular_velocity) override;
  void step(double dt, long step, double time) override;
  std::span<const ContactEvent> contacts() const override { return {}; }

 private:
  std::vector<Vec2> position_, velocity_;
  std::vector<double> heading_, angular_velocity_;
};

}  // namespace ptnsb
