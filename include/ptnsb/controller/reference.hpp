#pragma once
/// Reference forms, for tests only: the paper's formulas evaluated as printed, and brute-force
/// queries. The controller never calls them; it uses the sampled, overflow-free forms of
/// scale.hpp, behaviours.hpp, observer.hpp and the neighbour grid, which the tests compare with
/// these.
#include <Eigen/Core>
#include <vector>

#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/model/model.hpp"

namespace ptnsb::reference {

/// eta_l(t) of (3): (lT)^h / (t0 + lT - t)^h before t0 + lT, 1 afterwards (infinite at t0 + lT-).
double eta(const Parameters& p, int l, double t);

/// mu_l(t) = eta_l'(t)/eta_l(t) = h / (t0 + lT - t) before t0 + lT, 0 afterwards.
double mu(const Parameters& p, int l, double t);

/// The collision-avoidance task function f_io of (6) for centre distance d and r_ij = r_i + r_j:
/// R exp((R - d)/(d - r_ij)) for r_ij < d <= R, R otherwise (also for d <= r_ij, where the paper
/// leaves it undefined). Infinite when the exponent overflows.
double avoidance_function(double d, double r_ij, double R);

/// J_io = df_io/dp_i, a 1x2 row, for follower i at p_i and its nearest neighbour at p_other. Zero
/// outside r_ij < d <= R.
Eigen::RowVector2d avoidance_jacobian(const Vec2& p_i, const Vec2& p_other, double r_ij, double R);

/// phat_i at t + dt from the snapshot estimates at t: the observer (5) as the controller runs it.
Vec2 observer_step(const Model& model, const std::vector<Vec2>& estimates,
                   const Vec2& leader_position, int i, double t);

/// The nearest other point to points[i] by scanning all of them (ties: the lowest index), O(N).
NeighbourGrid::Nearest nearest_brute_force(const std::vector<Vec2>& points, int i);

}  // namespace ptnsb::reference
