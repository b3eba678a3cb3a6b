#pragma once
/// What the closed loop needs of a plant (1): read positions, set velocities, step, report
/// contacts. Box2D (plant/) is one; IntegratorPlant (sim/integrator_plant.hpp) is another, with no
/// physics engine at all, so the loop can be tested and used without Box2D.
#include <span>

#include "ptnsb/model/contact_event.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb {

class Plant {
 public:
  virtual ~Plant() = default;
  /// Number of followers the plant moves.
  virtual int follower_count() const = 0;
  /// Writes every follower's position p_i into `out` (follower_count() elements).
  virtual void read_positions(std::span<Vec2> out) const = 0;
  /// Sets every follower's velocity, held over the next step (zero-order hold). For a robot that
  /// turns it is the body's (its axle point's) velocity, v_i (cos theta_i, sin theta_i) + w_i.
  virtual void set_velocities(std::span<const Vec2> velocity) = 0;
  /// True if the plant's bodies turn (read_headings() and set_angular_velocities() do): a model
  /// with robots that turn needs such a plant (the Stepper refuses another).
  virtual bool turns_bodies() const { return false; }
  /// Writes every follower's heading theta_i (rad) into `out`; a plant whose bodies do not turn
  /// writes 0.
  virtual void read_headings(std::span<double> out) const;
  /// Sets every follower's turn rate omega_i (rad/s), held over the next step with the velocities.
  /// A plant whose bodies do not turn (the default) throws std::logic_error for any non-zero one.
  virtual void set_angular_velocities(std::span<const double> angular_velocity);
  /// Advances by `dt`. Contacts that begin during it are stamped with `step` (the index of the
  /// step being taken) and `time` (its start, t0 + step dt: the instant of the positions in which
  /// the contact was found, as trajectory.csv's row of that step shows them).
  virtual void step(double dt, long step, double time) = 0;
  /// Every contact begun so far, oldest first (empty for a plant without collisions).
  virtual std::span<const ContactEvent> contacts() const = 0;
  /// The largest move per step the plant integrates faithfully; kInfinity if there is no limit.
  virtual double max_translation_per_step() const { return kInfinity; }
  /// The largest turn per step the plant integrates faithfully (rad); kInfinity if no limit.
  virtual double max_rotation_per_step() const { return kInfinity; }
};

}  // namespace ptnsb
