#include "ptnsb/safety/safe_commands.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ptnsb/base/number_format.hpp"
#include "safety/safety_filter.hpp"

namespace ptnsb {

namespace safety_filter {

void build_grid(NeighbourGrid& grid, const std::vector<Vec2>& positions, double reach) {
  grid.build(positions, std::max(reach, 1e-9));
}

void add_neighbour_constraints(const NeighbourQuery& query, ConstraintList& constraints) {
  add_shared_neighbour_constraints(
      query, [](int) { return 0.5; }, [](int, double) {}, constraints);
}

}  // namespace safety_filter

double filter_speed_bound(const SafetyFilterDef& def) {
  if (std::isfinite(def.max_speed)) return def.max_speed;
  return std::max(0.0, kMaxTranslationPerStep / def.dt - def.k_w);
}

double filter_reach(const SafetyFilterDef& def, double max_radius, double speed_bound) {
  return 2 * max_radius + def.margin + 2 * def.dt * (speed_bound + def.k_w) / def.kappa;
}

std::vector<SafeVelocity> safe_commands(std::span<const Vec2> positions,
                                        std::span<const double> radii,
                                        std::span<const Vec2> nominal, const SafetyFilterDef& def) {
  const std::size_t n = positions.size();
  if (radii.size() != n || nominal.size() != n) {
    throw std::invalid_argument(
        "safe_commands: expected one radius and one nominal command per position (" +
        std::to_string(n) + "), got " + std::to_string(radii.size()) + " radii and " +
        std::to_string(nominal.size()) + " nominal commands");
  }
  const auto positive_finite = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive_finite(def.dt)) {
    throw std::invalid_argument("safe_commands: expected dt > 0 (s), got " +
                                std::to_string(def.dt));
  }
  if (!(std::isfinite(def.margin) && def.margin >= 0)) {
    throw std::invalid_argument("safe_commands: expected margin >= 0 (m), got " +
                                std::to_string(def.margin));
  }
  if (!(std::isfinite(def.k_w) && def.k_w >= 0)) {
    throw std::invalid_argument("safe_commands: expected k_w >= 0 (m/s), got " +
                                std::to_string(def.k_w));
  }
  if (!(def.kappa > 0 && def.kappa <= 1)) {
    throw std::invalid_argument("safe_commands: expected kappa in (0, 1], got " +
                                std::to_string(def.kappa));
  }
  if (!(def.max_speed >= 0)) {
    throw std::invalid_argument(
        "safe_commands: expected max_speed >= 0 (m/s; inf: no limit), got " +
        std::to_string(def.max_speed));
  }
  // The pre-run check's bounds on a scene (docs/checks.md: coordinate_too_large,
  // speed_too_large, radius_too_large): beyond them a pair's distance or a command's square
  // overflows (positions at 1e308 sized the neighbour grid from an infinite extent, and failed
  // with "cannot create std::vector larger than max_size()").
  constexpr double kLimit = 1e6;
  const auto vector_text = [](const Vec2& v) {
    std::string text = "(";
    text.append(format_number(v.x())).append(", ").append(format_number(v.y())).append(")");
    return text;
  };
  const auto within = [&](const Vec2& v) {
    return v.allFinite() && v.cwiseAbs().maxCoeff() <= kLimit;
  };
  double max_radius = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::string which = "[";
    which.append(std::to_string(i)).append("] (follower ").append(std::to_string(i)).append(")");
    if (!within(positions[i])) {
      throw std::invalid_argument("safe_commands: positions" + which + " is " +
                                  vector_text(positions[i]) +
                                  ": expected finite coordinates with |x|, |y| <= 1e6 m");
    }
    if (!within(nominal[i])) {
      throw std::invalid_argument("safe_commands: nominal" + which + " is " +
                                  vector_text(nominal[i]) +
                                  ": expected finite components with |u_x|, |u_y| <= 1e6 m/s");
    }
    if (!(std::isfinite(radii[i]) && radii[i] >= 0 && radii[i] <= kLimit)) {
      throw std::invalid_argument("safe_commands: radii" + which + " is " +
                                  format_number(radii[i]) +
                                  ": expected a finite radius in [0, 1e6] m");
    }
    max_radius = std::max(max_radius, radii[i]);
  }
  const double speed_bound = filter_speed_bound(def);
  const double reach = filter_reach(def, max_radius, speed_bound);
  const std::vector<Vec2> points(positions.begin(), positions.end());
  NeighbourGrid grid;
  if (n > 0) safety_filter::build_grid(grid, points, reach);
  std::vector<SafeVelocity> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    safety_filter::ConstraintList constraints;
    safety_filter::add_neighbour_constraints({.grid = grid,
                                              .positions = points,
                                              .radii = radii,
                                              .filter = def,
                                              .i = static_cast<int>(i),
                                              .reach = reach},
                                             constraints);
    out.push_back(solve_safe_velocity(constraints.view(), nominal[i], speed_bound));
  }
  return out;
}

}  // namespace ptnsb
