#pragma once
/// The controller's output for one follower, as every monitor (recorders, checks, renderer) sees
/// it.
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// What the controller decides for one follower at one step.
struct FollowerCommand {
  Vec2 input{0, 0};                     ///< u_i of (8)
  Vec2 next_estimate{0, 0};             ///< phat_i at t + dt, the observer (5)
  int nearest = -1;                     ///< p*_i: nearest other follower (-1 if N = 1)
  double nearest_distance = kInfinity;  ///< |p_i - p*_i|
  bool conflict = false;  ///< J_io != 0 (d <= R): sets the latch, psi switches to mu_3
  bool contact = false;   ///< the controller saw d <= r_i + r_j (Box2D's listener is the check)
};

}  // namespace ptnsb
