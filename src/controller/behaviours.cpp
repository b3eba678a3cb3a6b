#include "ptnsb/controller/behaviours.hpp"

#include <cmath>

#include "ptnsb/controller/switching.hpp"

namespace ptnsb {

// Overflow-free form of (6). With x = (R - d)/(d - r_ij) >= 0, f = R e^x, J = -|J| n^T,
// |J| = f (R - r_ij)/(d - r_ij)^2, J^+ = J^T/|J|^2 = -n/|J| and f~ = R - f:
//   J^+ gain f~ = n gain (f - R)/|J| = n gain (1 - e^-x) (d - r_ij)^2/(R - r_ij),
//   k_w sign(f~) J^T/|J| = -k_w sign(f~) n,
//   I - J^+ J = I - n n^T.
// Every factor stays finite for every d in the zone: f itself, which overflows for d near r_ij, is
// never formed. As d -> r_ij the velocity tends to k_w n, a push straight out.
AvoidanceVelocity avoidance_velocity(const Parameters& p, const AvoidanceDef& def) {
  const double d = def.distance, r_ij = def.contact_distance, gain = def.gain, dt = def.dt;
  const double zone = def.zone.value_or(p.R);
  const Vec2& direction = def.direction;
  AvoidanceVelocity out;
  out.contact = d <= r_ij;  // also with (6) switched off: the controller's own overlap record
  if (!p.avoidance || d > zone) return out;
  out.conflict = true;
  out.projector = Mat2::Identity() - direction * direction.transpose();
  if (out.contact) {
    // Overlap: f_io is undefined. Push apart along n by the overlap within one step at most, plus
    // k_w, the limit of the in-zone velocity; finite for any d >= 0.
    out.velocity = direction * (gain * (r_ij - d) + p.k_w);
    return out;
  }
  const double x = (zone - d) / (d - r_ij);
  const double one_minus_ratio = -std::expm1(-x);  // 1 - R/f = (f - R)/f
  const double newton =
      (d - r_ij) * (d - r_ij) / (zone - r_ij);  // (f - R)/|J| = one_minus_ratio * newton
  // f~ / |J| < 0 inside the zone; what the sign() sees, scaled by 1/|J| so nothing overflows.
  const double error_over_jacobian = -one_minus_ratio * newton;
  const double predicted = (1.0 - dt * gain) * error_over_jacobian;
  // f~/|J| has units of distance (the Newton step to the zone's edge): the boundary layer is a
  // width.
  const double s =
      switching(p.sign_mode, error_over_jacobian, predicted, dt * p.k_w, p.boundary_layer);
  out.velocity = direction * (gain * one_minus_ratio * newton - p.k_w * s);
  return out;
}

Vec2 formation_velocity(const Parameters& p, const Vec2& formation_error, const Vec2& estimate_rate,
                        double gain, double dt) {
  Vec2 v = gain * formation_error + estimate_rate;
  for (int k = 0; k < 2; ++k) {
    const double predicted = (1.0 - dt * gain) * formation_error[k];
    v[k] +=
        p.k_w * switching(p.sign_mode, formation_error[k], predicted, dt * p.k_w, p.boundary_layer);
  }
  return v;
}

}  // namespace ptnsb
