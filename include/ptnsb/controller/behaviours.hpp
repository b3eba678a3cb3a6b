#pragma once
/// The two behaviours of Sec. III and their null-space composition (8), for one follower.
#include <optional>

#include "ptnsb/model/parameters.hpp"
#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// What (6) gives for one follower, computed without overflow (see behaviours.cpp).
struct AvoidanceVelocity {
  Vec2 velocity{0, 0};                ///< v_io
  Mat2 projector = Mat2::Identity();  ///< I_2 - J_io^+ J_io
  bool conflict = false;              ///< J_io != 0: d <= R (the zone, including its edge)
  bool contact = false;  ///< d <= r_ij, also with (6) off: overlap; (6) then uses a safe push
};

/// Follower i and what it avoids, for avoidance_velocity().
struct AvoidanceDef {
  double distance = 0;          ///< d: to the other follower's centre (or the obstacle's surface)
  Vec2 direction{1, 0};         ///< n = (p_i - p*)/d, chosen by the caller when d = 0
  double contact_distance = 0;  ///< r_ij (or the obstacle's contact distance)
  double gain = 0;              ///< the sampled c_io + k_io mu_2
  double dt = 0;                ///< the sampling step
  /// The zone (r_ij < zone <= R) in place of R: the liveness rule's yielded zone (zone_radius());
  /// none: R.
  std::optional<double> zone = std::nullopt;
};

/// v_io of (6) against the nearest other follower (or an obstacle).
AvoidanceVelocity avoidance_velocity(const Parameters& p, const AvoidanceDef& def);

/// The zone of (6) that follower i applies to a neighbour or obstacle at contact distance
/// `contact` (r_ij, or the obstacle's) once its zone has yielded by y in [0, 1]: R at y = 0,
/// shrinking linearly to contact + safety_margin at y = 1 (never below it, never above R).
inline double zone_radius(const Parameters& p, double yield, double contact) {
  if (!(yield > 0)) return p.R;
  const double floor = contact + p.safety_margin;
  return floor >= p.R ? p.R : p.R - yield * (p.R - floor);
}

/// v_if of (7): psi f~_if + phat_i' + k_w sign(f~_if), with J_if = I_2.
/// `gain` is the sampled psi_i; `estimate_rate` is phat_i' over the same step.
Vec2 formation_velocity(const Parameters& p, const Vec2& formation_error, const Vec2& estimate_rate,
                        double gain, double dt);

/// (8): u_i = v_io + (I_2 - J_io^+ J_io) v_if.
inline Vec2 compose(const AvoidanceVelocity& avoidance, const Vec2& formation) {
  return avoidance.velocity + avoidance.projector * formation;
}

}  // namespace ptnsb
