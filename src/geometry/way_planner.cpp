#include "ptnsb/geometry/way_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "ptnsb/geometry/segment.hpp"

namespace ptnsb {
namespace {

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = p - closest_on_segment(a, b, p);
  return std::hypot(d.x(), d.y());
}

double segment_segment_distance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (segments_cross(a, b, c, d)) return 0;
  return std::min(std::min(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                  std::min(point_segment_distance(c, a, b), point_segment_distance(d, a, b)));
}

bool inside_convex(const std::vector<Vec2>& ccw, const Vec2& p) {
  for (std::size_t k = 0; k < ccw.size(); ++k) {
    if (cross(ccw[(k + 1) % ccw.size()] - ccw[k], p - ccw[k]) < 0) return false;
  }
  return true;
}

}  // namespace

double segment_obstacle_distance(const Obstacle& o, const Vec2& a, const Vec2& b) {
  switch (o.shape) {
    case ObstacleShape::circle:
      return std::max(0.0, point_segment_distance(o.center, a, b) - o.radius);
    case ObstacleShape::segment:
      return segment_segment_distance(a, b, o.points[0], o.points[1]);
    case ObstacleShape::polygon:
      break;
  }
  if (inside_convex(o.points, a) || inside_convex(o.points, b)) return 0;
  double d = kInfinity;
  for (std::size_t k = 0; k < o.points.size(); ++k) {
    d = std::min(d,
                 segment_segment_distance(a, b, o.points[k], o.points[(k + 1) % o.points.size()]));
  }
  return d;
}

bool way_blocked(std::span<const Obstacle> obstacles, const ObstacleIndex& index,
                 const Clearance& clearance, const Vec2& a, const Vec2& b, double piece,
                 std::size_t* work) {
  const double length = (b - a).norm();
  // A non-finite end (a run whose estimates diverged) has nothing to steer round: the law is
  // the paper's there. At most kMaxPieces pieces, so that no segment costs more than that many
  // index queries (a segment of 1e300 m would otherwise never end).
  if (obstacles.empty() || !std::isfinite(length)) return false;
  constexpr double kMaxPieces = 1e5;
  const auto pieces =
      static_cast<long>(std::min(kMaxPieces, std::max(1.0, std::ceil(length / piece))));
  const double reach = clearance.max();
  bool blocked = false;
  std::size_t measured = 0;
  long k = 0;
  for (; k < pieces && !blocked; ++k) {
    // Consecutive pieces share their ends exactly (the same formula at the same k).
    const Vec2 q0 =
        k == 0 ? a : Vec2(a + (b - a) * (static_cast<double>(k) / static_cast<double>(pieces)));
    const Vec2 q1 =
        k + 1 == pieces
            ? b
            : Vec2(a + (b - a) * (static_cast<double>(k + 1) / static_cast<double>(pieces)));
    const Vec2 grown(reach, reach);
    const Box box{q0.cwiseMin(q1) - grown, q0.cwiseMax(q1) + grown};
    index.for_each_in_box(box, [&](std::size_t o, const Box&) {
      if (blocked) return;
      const Obstacle& obstacle = obstacles[o];
      const double c = clearance.of(obstacle.shape);
      ++measured;
      const double d = segment_obstacle_distance(obstacle, q0, q1);
      if (!(d < c)) return;
      // A start already within the clearance may move away or along the surface, not closer.
      const double from_start = surface_point(obstacle, a).distance;
      if (d < std::min(c, from_start)) blocked = true;
    });
  }
  if (work != nullptr) *work += static_cast<std::size_t>(k) + measured;
  return blocked;
}

Box obstacles_bounding_box(std::span<const Obstacle> obstacles) {
  if (obstacles.empty()) return {};
  Box out = bounding_box(obstacles[0]);
  for (const Obstacle& o : obstacles) {
    const Box b = bounding_box(o);
    out.min = out.min.cwiseMin(b.min);
    out.max = out.max.cwiseMax(b.max);
  }
  return out;
}

WaySearch plan_way(std::span<const Obstacle> obstacles, const ObstacleIndex& index,
                   const Box& obstacles_box, const WayPlannerDef& def, const Vec2& start,
                   const Vec2& goal) {
  WaySearch out;
  const Clearance& clearance = def.clearance;
  const double h = def.cell;
  // Ends that are not finite, or so far out that the grid's indices would overflow (a diverged
  // run's target), are not searched: the search says nothing, as when it runs out of budget.
  const auto on_grid = [&](const Vec2& p) {
    return std::abs(p.x()) / h < 1e15 && std::abs(p.y()) / h < 1e15;  // false for inf and NaN
  };
  if (!(h > 0) || !on_grid(start) || !on_grid(goal)) {
    out.result = WaySearch::Result::budget;
    return out;
  }
  const auto free_point = [&](const Vec2& p) {
    bool free = true;
    index.for_each_surface_near(obstacles, p, clearance.max(),
                                [&](int, ObstacleShape shape, const SurfacePoint& sp) {
                                  if (sp.distance < clearance.of(shape)) free = false;
                                });
    return free;
  };
  const auto blocked = [&](const Vec2& a, const Vec2& b) {
    return way_blocked(obstacles, index, clearance, a, b, def.piece, &out.visibility_work);
  };
  if (!free_point(goal)) {
    out.result = WaySearch::Result::goal_blocked;
    return out;
  }
  if (!blocked(start, goal)) {
    out.result = WaySearch::Result::found;
    out.points = {goal};
    out.length = (goal - start).norm();
    return out;
  }
  // The region searched: beyond the obstacles' box (grown by the clearance) everything is free,
  // so a shortest way never leaves it by more than a cell or two.
  const double grow = clearance.max() + 2 * h;
  const Vec2 margin(2 * h, 2 * h), grown(grow, grow);
  const Vec2 lo = (obstacles_box.min - grown).cwiseMin(start.cwiseMin(goal) - margin);
  const Vec2 hi = (obstacles_box.max + grown).cwiseMax(start.cwiseMax(goal) + margin);
  const auto ix0 = static_cast<std::int64_t>(std::floor(lo.x() / h));
  const auto iy0 = static_cast<std::int64_t>(std::floor(lo.y() / h));
  const auto ix1 = static_cast<std::int64_t>(std::floor(hi.x() / h)) + 1;
  const auto iy1 = static_cast<std::int64_t>(std::floor(hi.y() / h)) + 1;
  const std::int64_t nx = ix1 - ix0 + 1;

  struct Node {
    Vec2 pos;
    double g;
    int parent;
    bool closed;
  };
  std::vector<Node> nodes;
  nodes.push_back({start, 0.0, -1, false});       // 0: the start
  nodes.push_back({goal, kInfinity, -1, false});  // 1: the goal
  std::unordered_map<std::int64_t, int> node_of;  // grid point -> node (-1: not free)
  const auto key = [&](std::int64_t ix, std::int64_t iy) { return (iy - iy0) * nx + (ix - ix0); };
  const auto node_at = [&](std::int64_t ix, std::int64_t iy) -> int {
    if (ix < ix0 || ix > ix1 || iy < iy0 || iy > iy1) return -1;
    const auto [it, inserted] = node_of.try_emplace(key(ix, iy), -1);
    if (inserted) {
      const Vec2 p(static_cast<double>(ix) * h, static_cast<double>(iy) * h);
      if (free_point(p)) {
        it->second = static_cast<int>(nodes.size());
        nodes.push_back({p, kInfinity, -1, false});
      }
    }
    return it->second;
  };
  using Entry = std::tuple<double, std::uint64_t, int>;  // f, push order, node
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  std::uint64_t order = 0;
  const auto heuristic = [&](const Vec2& p) { return (goal - p).norm(); };
  // Theta*'s relaxation of s from u: through u's parent when that segment is clear.
  const auto relax = [&](int u, int s) {
    const Node& nu = nodes[u];
    double g;
    int parent;
    if (nu.parent >= 0 && !blocked(nodes[nu.parent].pos, nodes[s].pos)) {
      parent = nu.parent;
      g = nodes[parent].g + (nodes[s].pos - nodes[parent].pos).norm();
    } else if (!blocked(nu.pos, nodes[s].pos)) {
      parent = u;
      g = nu.g + (nodes[s].pos - nu.pos).norm();
    } else {
      return;
    }
    if (g < nodes[s].g) {
      nodes[s].g = g;
      nodes[s].parent = parent;
      open.emplace(g + heuristic(nodes[s].pos), order++, s);
    }
  };
  const auto cell_of = [&](const Vec2& p) {
    return std::pair{static_cast<std::int64_t>(std::floor(p.x() / h)),
                     static_cast<std::int64_t>(std::floor(p.y() / h))};
  };
  // Not a structured binding: clang before 16 cannot capture one in a lambda (the fuzz build).
  const std::pair<std::int64_t, std::int64_t> goal_cell = cell_of(goal);
  const std::int64_t gx = goal_cell.first, gy = goal_cell.second;
  const auto near_goal = [&](std::int64_t ix, std::int64_t iy) {
    return ix >= gx - 1 && ix <= gx + 2 && iy >= gy - 1 && iy <= gy + 2;
  };
  nodes[0].closed = true;
  {
    const auto [sx, sy] = cell_of(start);
    for (std::int64_t dy = -1; dy <= 2; ++dy) {
      for (std::int64_t dx = -1; dx <= 2; ++dx) {
        const int s = node_at(sx + dx, sy + dy);
        if (s >= 0) relax(0, s);
      }
    }
  }
  while (!open.empty()) {
    const auto [f, seq, u] = open.top();
    open.pop();
    if (nodes[u].closed) continue;
    nodes[u].closed = true;
    if (u == 1) {
      out.result = WaySearch::Result::found;
      out.length = nodes[1].g;
      for (int v = 1; v > 0; v = nodes[v].parent) out.points.push_back(nodes[v].pos);
      std::reverse(out.points.begin(), out.points.end());
      return out;
    }
    // Both budgets are checked once an expansion: its at most 18 visibility tests overrun the
    // second by at most 18 tests.
    if (++out.expanded > def.budget || out.visibility_work > def.visibility_budget) {
      out.result = WaySearch::Result::budget;
      return out;
    }
    const auto [ux, uy] = cell_of(nodes[u].pos + Vec2(h / 2, h / 2));  // the grid point's own
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int s = node_at(ux + dx, uy + dy);
        if (s >= 0 && !nodes[s].closed) relax(u, s);
      }
    }
    if (near_goal(ux, uy)) relax(u, 1);
  }
  out.result = WaySearch::Result::unreachable;
  return out;
}

}  // namespace ptnsb
