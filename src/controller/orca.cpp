#include "ptnsb/controller/orca.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "base/thread_pool.hpp"
#include "ptnsb/controller/observer.hpp"

namespace ptnsb {
namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The unit direction of half-plane k's boundary line, with the feasible side on its left.
Vec2 line_direction(const HalfPlane& h) {
  return Vec2(-h.normal.y(), h.normal.x());
}

// What the 1-D program on one line optimises: the point closest to `target`, or the point
// farthest along `direction` (the 3-D fallback's inner program).
struct Objective {
  Vec2 target{0, 0};
  Vec2 direction{0, 0};
  bool along_direction = false;
};

// The new optimum on the boundary line of half-plane k, inside the disk and half-planes 0..k-1
// (the paper's Sec. 5.2: when the current optimum violates half-plane k, the new one lies on its
// boundary). False when that part of the line is empty: the program is infeasible.
bool solve_on_line(std::span<const HalfPlane> h, std::size_t k, const Objective& objective,
                   double speed_bound, Vec2& result) {
  const Vec2 point = h[k].offset * h[k].normal;  // the line's point closest to the origin
  const Vec2 dir = line_direction(h[k]);
  const double disc = speed_bound * speed_bound - h[k].offset * h[k].offset;
  if (disc < 0) return false;  // the line misses the speed disk
  double lo = -std::sqrt(disc), hi = std::sqrt(disc);
  for (std::size_t j = 0; j < k; ++j) {
    // normal_j . (point + t dir) >= offset_j
    const double slope = h[j].normal.dot(dir);
    const double rhs = h[j].offset - h[j].normal.dot(point);
    if (std::abs(slope) <= 1e-12) {
      if (rhs > 1e-12) return false;  // parallel and entirely outside half-plane j
      continue;
    }
    if (slope > 0) {
      lo = std::max(lo, rhs / slope);
    } else {
      hi = std::min(hi, rhs / slope);
    }
    if (lo > hi) return false;
  }
  double t = 0;
  if (objective.along_direction) {
    const double s = objective.direction.dot(dir);
    t = s > 0 ? hi : s < 0 ? lo : std::clamp(0.0, lo, hi);
  } else {
    t = std::clamp(dir.dot(objective.target - point), lo, hi);
  }
  result = point + t * dir;
  return true;
}

// The 2-D program over h in order: returns h.size() on success (result the optimum), or the index
// of the half-plane that made it infeasible (result the optimum of those before it).
std::size_t linear_program_2d(std::span<const HalfPlane> h, const Objective& objective,
                              double speed_bound, Vec2& result) {
  if (objective.along_direction) {
    result = speed_bound * objective.direction;
  } else {
    const double norm = objective.target.norm();
    result = norm > speed_bound * (1 + 1e-12) ? Vec2(objective.target * (speed_bound / norm))
                                              : objective.target;
  }
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (h[k].normal.dot(result) >= h[k].offset) continue;
    Vec2 candidate = result;
    if (!solve_on_line(h, k, objective, speed_bound, candidate)) return k;
    result = candidate;
  }
  return h.size();
}

// The 3-D program of Sec. 5.3 from the 2-D one's failure at `begin`: min delta over v in the
// disk with normal_k . v >= offset_k - delta for the relaxed half-planes (k >= hard) and exactly
// for the hard ones. Incremental in delta: when half-plane i is violated by more than the current
// delta, the new optimum has delta = offset_i - normal_i . v, which turns every earlier relaxed
// half-plane j into (normal_j - normal_i) . v >= offset_j - offset_i, and the objective into
// max normal_i . v: a 2-D program with a linear objective.
double linear_program_3d(std::span<const HalfPlane> h, std::size_t hard, std::size_t begin,
                         double speed_bound, Vec2& result) {
  double delta = 0;
  std::vector<HalfPlane> projected;
  for (std::size_t i = begin; i < h.size(); ++i) {
    if (h[i].offset - h[i].normal.dot(result) <= delta) continue;
    projected.assign(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(hard));
    for (std::size_t j = hard; j < i; ++j) {
      const Vec2 normal = h[j].normal - h[i].normal;
      const double length = normal.norm();
      if (length <= 1e-12) continue;  // the same direction: j is violated no more than i
      projected.push_back({normal / length, (h[j].offset - h[i].offset) / length});
    }
    const Vec2 before = result;
    Objective objective;
    objective.direction = h[i].normal;
    objective.along_direction = true;
    // Infeasible only by round-off: the previous answer is then kept.
    if (linear_program_2d(projected, objective, speed_bound, result) < projected.size()) {
      result = before;
    }
    delta = std::max(delta, h[i].offset - h[i].normal.dot(result));
  }
  return delta;
}

}  // namespace

HalfPlane orca_half_plane(const OrcaNeighbour& neighbour, const Vec2& own_velocity, double tau,
                          double dt, double responsibility) {
  const Vec2& p = neighbour.relative_position;
  const Vec2& v = neighbour.relative_velocity;
  const double r = neighbour.combined_radius;
  const double d2 = p.squaredNorm(), r2 = r * r;
  Vec2 n(1, 0), u(0, 0);
  if (d2 > r2) {
    // Not overlapping: the truncated cone VO^tau. w runs from the cut-off disk's centre p / tau to
    // the relative velocity.
    const Vec2 w = v - p / tau;
    const double w2 = w.squaredNorm(), wp = w.dot(p);
    if (wp < 0 && wp * wp > r2 * w2) {
      // Closest to the cut-off arc (the angle between w and -p is below the cone's).
      const double wl = std::sqrt(w2);
      n = wl > 0 ? Vec2(w / wl) : Vec2(-p / std::sqrt(d2));
      u = (r / tau - wl) * n;
    } else {
      // Closest to a leg: the tangent from the origin to the disk D(p, r), on w's side of p.
      const double leg = std::sqrt(d2 - r2);
      Vec2 direction;
      if (cross(p, w) > 0) {  // left leg: p turned counter-clockwise by asin(r/|p|)
        direction = Vec2(p.x() * leg - p.y() * r, p.x() * r + p.y() * leg) / d2;
        n = Vec2(-direction.y(), direction.x());
      } else {  // right leg
        direction = Vec2(p.x() * leg + p.y() * r, -p.x() * r + p.y() * leg) / d2;
        n = Vec2(direction.y(), -direction.x());
      }
      u = v.dot(direction) * direction - v;
    }
  } else {
    // Overlapping: the cut-off at 1/dt separates the pair within one step.
    const Vec2 w = v - p / dt;
    const double wl = w.norm();
    if (wl > 0) {
      n = w / wl;
    } else if (d2 > 0) {
      n = -p / std::sqrt(d2);
    }
    u = (r / dt - wl) * n;
  }
  const Vec2 point = own_velocity + responsibility * u;
  return {n, n.dot(point)};
}

HalfPlane orca_obstacle_half_plane(double distance, const Vec2& normal, double contact_distance,
                                   double tau, double dt) {
  const double gap = distance - contact_distance;
  return {normal, gap > 0 ? -gap / tau : -gap / dt};
}

OrcaSolution orca_linear_program(std::span<const HalfPlane> half_planes, std::size_t hard,
                                 const Vec2& preferred, double speed_bound) {
  OrcaSolution out;
  Objective objective;
  objective.target = preferred;
  const std::size_t failed = linear_program_2d(half_planes, objective, speed_bound, out.velocity);
  if (failed == half_planes.size()) return out;
  out.feasible = false;
  // The obstacles' half-planes alone are infeasible (a follower pinned in a corner): relax all.
  const std::size_t keep = failed < hard ? 0 : hard;
  if (keep == 0 && hard > 0) {
    out.velocity = Vec2::Zero();
    out.violation = linear_program_3d(half_planes, 0, 0, speed_bound, out.velocity);
  } else {
    out.violation = linear_program_3d(half_planes, keep, failed, speed_bound, out.velocity);
  }
  return out;
}

void orca_commands(const Model& model, const State& state, const Vec2& leader_input,
                   std::span<const Vec2> velocity, ControllerWorkspace& workspace,
                   std::span<FollowerCommand> out) {
  const Parameters& p = model.params;
  const int n = model.follower_count();
  const double speed = baseline_speed_bound(model);
  const double tau = p.orca_time_horizon;
  const double gain = baseline_formation_gain(model, state);
  const double decay = observer_unit_decay(p, state.time, model.dt);
  const double max_radius = model.max_radius();
  if (n > 1) workspace.grid.build(state.position, p.R);
  const NeighbourGrid& grid = workspace.grid;
  auto block = [&](std::int64_t begin, std::int64_t end) {
    thread_local std::vector<std::pair<double, int>> candidates;
    thread_local std::vector<HalfPlane> half_planes;
    for (auto i = static_cast<int>(begin); i < static_cast<int>(end); ++i) {
      FollowerCommand& cmd = out[i];
      cmd = FollowerCommand{};
      observe_for_baseline(model, state, grid, decay, i, cmd);
      const Vec2& p_i = state.position[i];
      const double r_i = model.followers[i].extent();
      const Vec2 preferred = preferred_velocity(model, state, leader_input, i, gain, speed);
      half_planes.clear();
      // Obstacles first: they are kept hard by the fallback.
      const double obstacle_reach = r_i + kPolygonSkin + p.safety_margin + speed * tau;
      model.obstacle_index.for_each_surface_near(
          model.obstacles, p_i, obstacle_reach,
          [&](int, ObstacleShape shape, const SurfacePoint& sp) {
            if (!(sp.distance <= obstacle_reach)) return;
            half_planes.push_back(orca_obstacle_half_plane(
                sp.distance, sp.normal, obstacle_contact_distance(shape, r_i) + p.safety_margin,
                tau, model.dt));
          });
      const std::size_t hard = half_planes.size();
      // The nearest kOrcaMaxNeighbours of those that could reach follower i within tau, both at
      // the speed bound: found by widening the search until enough are in.
      if (n > 1) {
        const double reach = r_i + max_radius + p.safety_margin + 2 * speed * tau;
        double radius = std::min(reach, 2 * p.R);
        for (;;) {
          candidates.clear();
          grid.for_each_within(i, radius, [&](int j, double d) { candidates.emplace_back(d, j); });
          if (static_cast<int>(candidates.size()) >= kOrcaMaxNeighbours || radius >= reach) break;
          radius = std::min(reach, 2 * radius);
        }
        const auto keep = std::min<std::size_t>(candidates.size(), kOrcaMaxNeighbours);
        std::partial_sort(candidates.begin(),
                          candidates.begin() + static_cast<std::ptrdiff_t>(keep), candidates.end());
        for (std::size_t k = 0; k < keep; ++k) {
          const int j = candidates[k].second;
          const double r_j = model.followers[j].extent();
          if (candidates[k].first > r_i + r_j + p.safety_margin + 2 * speed * tau) continue;
          half_planes.push_back(orca_half_plane({.relative_position = state.position[j] - p_i,
                                                 .relative_velocity = velocity[i] - velocity[j],
                                                 .combined_radius = r_i + r_j + p.safety_margin},
                                                velocity[i], tau, model.dt));
        }
      }
      const OrcaSolution solution = orca_linear_program(half_planes, hard, preferred, speed);
      cmd.input = solution.velocity;
      cmd.formation = preferred;
      cmd.avoidance = solution.velocity - preferred;
      cmd.safety_changed = solution.velocity != preferred;
      cmd.safety_infeasible = !solution.feasible;
      cmd.safety_violation = solution.violation;
    }
  };
  for_each_follower(workspace.pool.get(), n, block);
}

void OrcaController::compute(const Model& model, const State& state, ControllerWorkspace& workspace,
                             std::span<FollowerCommand> out) {
  orca_commands(model, state, state.leader_input, state.velocity, workspace, out);
}

}  // namespace ptnsb
