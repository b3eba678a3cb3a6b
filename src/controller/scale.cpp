#include "ptnsb/controller/scale.hpp"

#include <cmath>

namespace ptnsb {
namespace {

// Steps are computed as t0 + k dt; a sample within this of tau counts as having reached it, so
// a dt that divides T reaches tau on the intended step despite round-off.
double time_tolerance(double tau, double dt) { return 1e-9 * std::max(dt, 1e-12 * std::abs(tau)); }

}  // namespace

double eta(const Parameters& p, int l, double t) {
  const double tau = p.prescribed_time(l);
  if (t >= tau) return 1.0;
  return std::pow(l * p.T / (tau - t), p.h);
}

double mu(const Parameters& p, int l, double t) {
  const double tau = p.prescribed_time(l);
  if (t >= tau) return 0.0;
  return p.h / (tau - t);
}

double PrescribedGain::decay(const Parameters& p, double t, double dt) const {
  const double tau = p.prescribed_time(l);
  const double tol = time_tolerance(tau, dt);
  const double constant = std::exp(-c * dt);
  if (t >= tau - tol) return constant;  // mu_l = 0 from tau on
  if (t + dt >= tau - tol) return 0.0;  // this step reaches tau: the exact flow ends at zero
  // exp(-int_t^{t+dt} k mu_l) = ((tau - t - dt)/(tau - t))^(k h)
  return constant * std::pow((tau - t - dt) / (tau - t), k * p.h);
}

double PrescribedGain::sampled(const Parameters& p, double t, double dt) const {
  return (1.0 - decay(p, t, dt)) / dt;
}

}  // namespace ptnsb
