#pragma once
/// The time-varying scale function (3) and its sampled-data form.
///
/// Design note (docs/paper-reading.md, section 3). The paper's gains contain mu_l = eta_l'/eta_l =
/// h/(tau - t), tau = t0 + l T, which is unbounded as t -> tau. Explicit Euler with the gain
/// evaluated at the sample time multiplies the error by 1 - dt (c + k mu_l), which exceeds 1 in
/// magnitude once dt k mu_l > 2: the loop explodes in the last few steps before tau. We instead
/// use, over each step [t, t+dt], the factor by which the continuous error dynamics e' = -(c + k
/// mu_l) e shrink the error exactly:
///     decay = exp(-c dt) ((tau - t - dt)/(tau - t))^(k h)   while t + dt < tau,
///     decay = 0                                            on the step that reaches tau,
///     decay = exp(-c dt)                                   afterwards,
/// and the equivalent gain g = (1 - decay)/dt in place of c + k mu_l. The gain never exceeds 1/dt,
/// so e+ = (1 - dt g) e = decay e never overshoots: stable for any dt, exact on the nominal error,
/// and the error is zero (up to the O(dt) terms of disturbance and sign()) from tau on.
#include "ptnsb/model/parameters.hpp"

namespace ptnsb {

/// Whether sample time t (= t0 + k dt) has reached tau, allowing for the round-off of t.
bool has_reached(double t, double tau, double dt);

/// A gain c + k mu_l(t) of the paper, as it is applied over one sampling period.
struct PrescribedGain {
  double c = 0;  ///< constant part
  double k = 0;  ///< multiplier of mu_l
  int l = 1;     ///< which scale function: prescribed time t0 + l T

  /// Factor in [0, 1] by which e' = -(c + k mu_l) e shrinks e over [t, t + dt].
  double decay(const Parameters& p, double t, double dt) const;
  /// (1 - decay)/dt: the constant gain that gives the same decay over the step; <= 1/dt.
  double sampled(const Parameters& p, double t, double dt) const;
};

}  // namespace ptnsb
