#include "ptnsb/controller/scale.hpp"

#include <cmath>
#include <limits>

namespace ptnsb {
bool has_reached(double t, double tau, double dt) {
  // Sample times are t0 + k dt; allow for their round-off so that a dt that divides T reaches tau
  // on the intended step.
  const double tolerance = 1e-9 * dt + 8 * std::numeric_limits<double>::epsilon() * std::abs(tau);
  return t >= tau - tolerance;
}

double PrescribedGain::decay(const Parameters& p, double t, double dt) const {
  const double tau = p.prescribed_time(l);
  const double constant = std::exp(-c * dt);
  if (has_reached(t, tau, dt)) return constant;  // mu_l = 0 from tau on
  if (has_reached(t + dt, tau, dt)) return 0.0;  // this step reaches tau: the flow ends at 0
  // exp(-int_t^{t+dt} k mu_l) = ((tau - t - dt)/(tau - t))^(k h)
  return constant * std::pow((tau - t - dt) / (tau - t), k * p.h);
}

double PrescribedGain::sampled(const Parameters& p, double t, double dt) const {
  return (1.0 - decay(p, t, dt)) / dt;
}

}  // namespace ptnsb
