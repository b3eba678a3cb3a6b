#include "ptnsb/geometry/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ptnsb/geometry/segment.hpp"

namespace ptnsb {
namespace {

// Distance from p to the "core" of an obstacle (a circle's centre point, or the segment/polygon
// itself) and the core's inflation radius: surface distance = core distance - inflation.
double core_distance(const Obstacle& o, const Vec2& p) {
  return o.shape == ObstacleShape::circle ? (p - o.center).norm() : surface_point(o, p).distance;
}

std::span<const Vec2> core_points(const Obstacle& o) {
  return o.shape == ObstacleShape::circle ? std::span<const Vec2>(&o.center, 1)
                                          : std::span<const Vec2>(o.points);
}

}  // namespace

std::string_view to_string(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::circle:
      return "circle";
    case ObstacleShape::segment:
      return "segment";
    case ObstacleShape::polygon:
      return "polygon";
  }
  return "?";
}

Obstacle Obstacle::circle(const Vec2& center, double radius) {
  Obstacle o;
  o.shape = ObstacleShape::circle;
  o.center = center;
  o.radius = radius;
  return o;
}

Obstacle Obstacle::segment(const Vec2& from, const Vec2& to) {
  Obstacle o;
  o.shape = ObstacleShape::segment;
  o.points = {from, to};
  return o;
}

Obstacle Obstacle::polygon(std::vector<Vec2> points) {
  Obstacle o;
  o.shape = ObstacleShape::polygon;
  o.points = std::move(points);
  return o;
}

SurfacePoint surface_point(const Obstacle& o, const Vec2& p) {
  SurfacePoint out;
  switch (o.shape) {
    case ObstacleShape::circle:
      return circle_surface_point(o.center, o.radius, p);
    case ObstacleShape::segment: {
      const Vec2& a = o.points[0];
      const Vec2& b = o.points[1];
      const Vec2 d = p - closest_on_segment(a, b, p);
      const double r = std::hypot(d.x(), d.y());
      out.distance = r;
      if (r > 0) {
        out.normal = d / r;
      } else {
        const Vec2 t = (b - a).normalized();
        out.normal = Vec2(-t.y(), t.x());
      }
      return out;
    }
    case ObstacleShape::polygon: {
      // Counter-clockwise: edge k's outward normal is its direction turned -90 degrees.
      const std::size_t n = o.points.size();
      double deepest = -kInfinity;
      Vec2 deepest_normal{1, 0};
      double best = kInfinity;
      Vec2 best_offset{0, 0};
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& a = o.points[k];
        const Vec2& b = o.points[(k + 1) % n];
        const Vec2 t = (b - a).normalized();
        const Vec2 outward(t.y(), -t.x());
        const double s = outward.dot(p - a);
        if (s > deepest) {
          deepest = s;
          deepest_normal = outward;
        }
        const Vec2 d = p - closest_on_segment(a, b, p);
        const double d2 = d.squaredNorm();
        if (d2 < best) {
          best = d2;
          best_offset = d;
        }
      }
      if (deepest <= 0) {  // inside (or on the boundary): the nearest face pushes out
        out.distance = deepest;
        out.normal = deepest_normal;
        return out;
      }
      out.distance = std::sqrt(best);
      out.normal = out.distance > 0 ? Vec2(best_offset / out.distance) : deepest_normal;
      return out;
    }
  }
  return out;
}

Box bounding_box(const Obstacle& o) {
  if (o.shape == ObstacleShape::circle) {
    return {o.center - Vec2(o.radius, o.radius), o.center + Vec2(o.radius, o.radius)};
  }
  Box b{o.points.front(), o.points.front()};
  for (const Vec2& q : o.points) {
    b.min = b.min.cwiseMin(q);
    b.max = b.max.cwiseMax(q);
  }
  return b;
}

double obstacle_gap(const Obstacle& a, const Obstacle& b) {
  // Two convex sets apart are closest at a vertex of one of them (a circle: its centre, inflated).
  const double inflation = (a.shape == ObstacleShape::circle ? a.radius : 0.0) +
                           (b.shape == ObstacleShape::circle ? b.radius : 0.0);
  double core = kInfinity;
  for (const Vec2& q : core_points(a)) core = std::min(core, core_distance(b, q));
  for (const Vec2& q : core_points(b)) core = std::min(core, core_distance(a, q));
  // Crossing segments/edges touch without a vertex inside the other.
  if (a.shape != ObstacleShape::circle && b.shape != ObstacleShape::circle) {
    const auto edges = [](const Obstacle& o) {
      return o.shape == ObstacleShape::segment ? std::size_t{1} : o.points.size();
    };
    for (std::size_t i = 0; i < edges(a); ++i) {
      const Vec2& p0 = a.points[i];
      const Vec2& p1 = a.points[(i + 1) % a.points.size()];
      for (std::size_t j = 0; j < edges(b); ++j) {
        const Vec2& q0 = b.points[j];
        const Vec2& q1 = b.points[(j + 1) % b.points.size()];
        if (segments_cross(p0, p1, q0, q1)) return 0;
      }
    }
  }
  return std::max(0.0, core - inflation);
}

std::string polygon_problem(std::span<const Vec2> points, bool* reversed) {
  *reversed = false;
  const std::size_t n = points.size();
  if (n < 3) return "expected at least 3 points, got " + std::to_string(n);
  double area2 = 0;
  for (std::size_t k = 0; k < n; ++k) area2 += cross(points[k], points[(k + 1) % n]);
  // The outline's size, for relative tolerances.
  double extent = 0;
  for (const Vec2& q : points) extent = std::max(extent, (q - points[0]).norm());
  if (!(std::abs(area2) > 1e-12 * std::max(extent * extent, 1e-300))) {
    return "degenerate polygon: its points are collinear or repeated (area 0)";
  }
  const double sense = area2 > 0 ? 1.0 : -1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = points[k];
    const Vec2& b = points[(k + 1) % n];
    const Vec2& c = points[(k + 2) % n];
    if ((b - a).norm() <= 1e-12 * extent) {
      return "degenerate polygon: points " + std::to_string(k) + " and " +
             std::to_string((k + 1) % n) + " coincide";
    }
    if (sense * cross(b - a, c - b) < -1e-12 * extent * extent) {
      return "not convex: the turn at point " + std::to_string((k + 1) % n) +
             " goes the other way (split it into convex pieces)";
    }
  }
  // Convex turns everywhere but winding more than once (a star): the angles sum beyond 2 pi.
  double turning = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 u = points[(k + 1) % n] - points[k];
    const Vec2 v = points[(k + 2) % n] - points[(k + 1) % n];
    turning += std::atan2(cross(u, v), u.dot(v));
  }
  if (std::abs(turning) > 2 * 3.14159265358979323846 + 1e-6) {
    return "not convex: the outline winds around more than once (it crosses itself)";
  }
  *reversed = area2 < 0;
  return "";
}

ObstacleIndex::ObstacleIndex(std::span<const Obstacle> obstacles, double cell) {
  size_ = obstacles.size();
  if (size_ == 0) return;
  std::vector<Box> boxes;
  boxes.reserve(size_);
  for (const Obstacle& o : obstacles) boxes.push_back(bounding_box(o));
  Vec2 lo = boxes[0].min, hi = boxes[0].max;
  for (const Box& b : boxes) {
    lo = lo.cwiseMin(b.min);
    hi = hi.cwiseMax(b.max);
  }
  const Vec2 extent = hi - lo;
  cell_ = std::max({cell, 1e-9, extent.maxCoeff() / 1024});
  min_x_ = lo.x();
  min_y_ = lo.y();
  nx_ = static_cast<std::int64_t>(extent.x() / cell_) + 1;
  ny_ = static_cast<std::int64_t>(extent.y() / cell_) + 1;
  // Counting sort of (cell, obstacle) entries.
  std::vector<std::int64_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  auto each_cell = [&](const Box& b, auto&& fn) {
    for (std::int64_t cy = clamp_y(b.min.y()); cy <= clamp_y(b.max.y()); ++cy) {
      for (std::int64_t cx = clamp_x(b.min.x()); cx <= clamp_x(b.max.x()); ++cx) {
        fn(cy * nx_ + cx);
      }
    }
  };
  for (const Box& b : boxes) each_cell(b, [&](std::int64_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  entries_.resize(static_cast<std::size_t>(count.back()));
  for (int k = 0; k < static_cast<int>(boxes.size()); ++k) {
    const Box& b = boxes[k];
    const Obstacle& o = obstacles[k];
    const Entry e{b,
                  o.center,
                  o.radius,
                  k,
                  static_cast<std::int32_t>(clamp_x(b.min.x())),
                  static_cast<std::int32_t>(clamp_y(b.min.y())),
                  0,
                  o.shape};
    each_cell(b, [&](std::int64_t c) {
      entries_[count[c]] = e;
      entries_[count[c]++].cell_x = static_cast<std::int32_t>(c % nx_);
    });
  }
}

bool segment_blocked(std::span<const Obstacle> obstacles, const ObstacleIndex& index, const Vec2& a,
                     const Vec2& b) {
  if (obstacles.empty() || a == b) return false;
  const Obstacle line = Obstacle::segment(a, b);
  bool blocked = false;
  index.for_each_in_box(Box{a.cwiseMin(b), a.cwiseMax(b)}, [&](std::size_t k, const Box&) {
    if (!blocked && obstacle_gap(line, obstacles[k]) <= 0) blocked = true;
  });
  return blocked;
}

}  // namespace ptnsb
