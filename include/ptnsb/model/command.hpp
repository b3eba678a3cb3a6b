#pragma once
/// The controller's output for one follower, as every monitor (recorders, checks, renderer) sees
/// it.
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// What the controller decides for one follower at one step.
struct FollowerCommand {
  Vec2 input{0, 0};      ///< u_i: (8), then the safety layer and the speed limit when they are on
  Vec2 avoidance{0, 0};  ///< v_io, the avoidance part of the nominal (8)
  Vec2 formation{0, 0};  ///< v_if of (7), before (8) projects it
  Vec2 next_estimate{0, 0};             ///< phat_i at t + dt, the observer (5)
  int nearest = -1;                     ///< p*_i: nearest other follower (-1 if N = 1)
  double nearest_distance = kInfinity;  ///< |p_i - p*_i|
  bool conflict = false;  ///< J_io != 0 (d <= R): sets the latch, psi switches to mu_3
  bool contact = false;   ///< the controller saw d <= r_i + r_j (Box2D's listener is the check)
  /// The nearest obstacle within R (-1: none), and the distance from p_i to its surface.
  int nearest_obstacle = -1;
  double obstacle_distance = kInfinity;
  bool obstacle_contact = false;  ///< the controller saw that surface within r_i (+ Box2D's skin)
  /// (6) was taken against the obstacle (it was nearer than the nearest follower), not a follower.
  bool avoiding_obstacle = false;

  // The safety layer and the speed limit (docs/safety.md); all false/zero when they are off.
  bool safety_changed = false;     ///< the layer moved the nominal command
  bool safety_infeasible = false;  ///< no command met every constraint: the least-violating one
  double safety_violation = 0;     ///< its largest violation (m/s), 0 when feasible
  bool saturated = false;          ///< the speed limit scaled the command
  bool deadlock_event = false;     ///< a deadlock was detected at this step
};

}  // namespace ptnsb
