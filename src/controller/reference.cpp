#include "ptnsb/controller/reference.hpp"

#include <cmath>

#include "ptnsb/controller/observer.hpp"

namespace ptnsb::reference {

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

double avoidance_function(double d, double r_ij, double R) {
  if (d <= r_ij || d > R) return R;
  return R * std::exp((R - d) / (d - r_ij));
}

Eigen::RowVector2d avoidance_jacobian(const Vec2& p_i, const Vec2& p_other, double r_ij, double R) {
  const Vec2 diff = p_i - p_other;
  const double d = diff.norm();
  if (d <= r_ij || d > R) return Eigen::RowVector2d::Zero();
  const double f = avoidance_function(d, r_ij, R);
  // df/dd = -f (R - r_ij)/(d - r_ij)^2, and dd/dp_i = n^T.
  return (-f * (R - r_ij) / ((d - r_ij) * (d - r_ij))) * (diff / d).transpose();
}

Vec2 observer_step(const Model& model, const std::vector<Vec2>& estimates,
                   const Vec2& leader_position, int i, double t) {
  return observer_step_with_decay(model, estimates, leader_position, i,
                                  observer_unit_decay(model.params, t, model.dt));
}

NeighbourGrid::Nearest nearest_brute_force(const std::vector<Vec2>& points, int i) {
  NeighbourGrid::Nearest best;
  for (int j = 0; j < static_cast<int>(points.size()); ++j) {
    if (j == i) continue;
    const double d = (points[j] - points[i]).norm();
    if (d < best.distance || (d == best.distance && j < best.index)) best = {j, d};
  }
  return best;
}

}  // namespace ptnsb::reference
