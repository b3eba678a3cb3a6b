#pragma once
/// Static convex obstacles (circles, segments, convex polygons), their signed distance, and the
/// uniform grid that finds the obstacles near a point without scanning them all
/// (docs/obstacles.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

enum class ObstacleShape { circle, segment, polygon };

std::string_view to_string(ObstacleShape shape);

/// One static obstacle. A circle uses `center` and `radius`; a segment `points` = {from, to}; a
/// polygon `points`, its vertices, convex and counter-clockwise (compile() normalises a clockwise
/// list).
struct Obstacle {
  ObstacleShape shape = ObstacleShape::circle;
  Vec2 center{0, 0};
  double radius = 0;
  std::vector<Vec2> points;

  static Obstacle circle(const Vec2& center, double radius);
  static Obstacle segment(const Vec2& from, const Vec2& to);
  static Obstacle polygon(std::vector<Vec2> points);
};

/// The closest point of an obstacle to a point p, and the signed distance to its surface.
struct SurfacePoint {
  /// Distance from p to the obstacle's surface: > 0 outside, < 0 inside (a circle or polygon),
  /// 0 on it.
  double distance = kInfinity;
  /// Unit normal pointing from the obstacle towards p (outward through the nearest face when p
  /// is inside). The obstacle lies entirely in the half-plane normal.(x - p) <= -distance: the
  /// supporting line of a convex set at its closest point.
  Vec2 normal{1, 0};
};

/// The signed distance from p to `obstacle` and the normal at the closest point. For a point on a
/// segment the normal is the segment's left normal (the segment's own tie-break).
SurfacePoint surface_point(const Obstacle& obstacle, const Vec2& p);

/// surface_point() of the circle of `center` and `radius`: the one computation both it and the
/// index's copies of the circles use, so that the two agree bitwise.
inline SurfacePoint circle_surface_point(const Vec2& center, double radius, const Vec2& p) {
  SurfacePoint out;
  const Vec2 d = p - center;
  const double r = std::hypot(d.x(), d.y());
  out.distance = r - radius;
  if (r > 0) out.normal = d / r;
  return out;
}

/// The axis-aligned bounding box of an obstacle.
struct Box {
  Vec2 min{0, 0}, max{0, 0};
};
Box bounding_box(const Obstacle& obstacle);

/// The smallest distance between two obstacles' surfaces (0 if they touch or overlap).
double obstacle_gap(const Obstacle& a, const Obstacle& b);

/// What is wrong with a polygon's vertex list, or "" if it is convex with a non-zero area.
/// `reversed` is set when the vertices are clockwise (the caller reverses them).
std::string polygon_problem(std::span<const Vec2> points, bool* reversed);

/// A uniform grid over the obstacles' bounding boxes, built once (obstacles do not move). Each
/// obstacle is listed in every cell its box overlaps; a query visits only the cells its box
/// overlaps and reports each obstacle once.
class ObstacleIndex {
 public:
  ObstacleIndex() = default;
  /// Builds the grid; `cell` > 0 is the side of a cell (the larger of R and the obstacles' median
  /// size is a good choice). At most ~1M cells: the cell grows to keep within that.
  ObstacleIndex(std::span<const Obstacle> obstacles, double cell);

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// Calls fn(k) once for each obstacle k whose bounding box comes within `radius` of p (a
  /// superset of the obstacles within `radius`: the caller measures the distance).
  template <class Fn>
  void for_each_near(const Vec2& p, double radius, Fn&& fn) const;

  /// Calls fn(k, box_k) once for each obstacle k whose bounding box box_k overlaps `box`
  /// (for_each_near's query is the square of side 2 radius about p).
  template <class Fn>
  void for_each_in_box(const Box& box, Fn&& fn) const;

  /// As for_each_near, calling fn(k, shape, surface_point(obstacles[k], p)), where `obstacles` are
  /// the ones the index was built from. A circle's surface point comes from the index's own copy
  /// of it (bitwise the same), so a query among pillars reads only the index's cells, not the
  /// obstacles scattered through `obstacles` in whatever order they were given.
  template <class Fn>
  void for_each_surface_near(std::span<const Obstacle> obstacles, const Vec2& p, double radius,
                             Fn&& fn) const;

 private:
  // One listing of an obstacle in a cell, with a copy of its box (and a circle's centre and
  // radius): a query reads the cell's entries one after the other instead of fetching each
  // obstacle from wherever its index puts it (a cache miss per candidate among thousands).
  struct Entry {
    Box box;
    Vec2 center;  // a circle's; unused otherwise
    double radius;
    int obstacle;
    // The cell holding the box's low corner, clamped to the grid (clamp_x(box.min.x()), ...).
    std::int32_t first_x, first_y;
    std::int32_t cell_x;  // the column of the cell this entry lists the obstacle in
    ObstacleShape shape;
  };
  // Calls fn(entry) for each entry whose box overlaps [qx0, qx1] x [qy0, qy1].
  template <class Fn>
  void for_each_entry_in(double qx0, double qy0, double qx1, double qy1, Fn&& fn) const;
  // The cell column (row) of x (y), clamped to the grid; inline: queries call it per candidate.
  std::int64_t clamp_x(double x) const {
    const double c = std::floor((x - min_x_) / cell_);
    return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(nx_ - 1)));
  }
  std::int64_t clamp_y(double y) const {
    const double c = std::floor((y - min_y_) / cell_);
    return static_cast<std::int64_t>(std::clamp(c, 0.0, static_cast<double>(ny_ - 1)));
  }
  double cell_ = 1, min_x_ = 0, min_y_ = 0;
  std::int64_t nx_ = 0, ny_ = 0;
  std::size_t size_ = 0;
  std::vector<std::int64_t> cell_start_;  // nx * ny + 1
  std::vector<Entry> entries_;            // by cell, in obstacle order within a cell
};

/// True if an obstacle of `obstacles` (indexed by `index`) crosses or touches the segment a-b: the
/// line of sight between two followers (the network's `line_of_sight`).
bool segment_blocked(std::span<const Obstacle> obstacles, const ObstacleIndex& index, const Vec2& a,
                     const Vec2& b);

template <class Fn>
void ObstacleIndex::for_each_near(const Vec2& p, double radius, Fn&& fn) const {
  for_each_entry_in(p.x() - radius, p.y() - radius, p.x() + radius, p.y() + radius,
                    [&](const Entry& e) { fn(e.obstacle); });
}

template <class Fn>
void ObstacleIndex::for_each_in_box(const Box& box, Fn&& fn) const {
  for_each_entry_in(box.min.x(), box.min.y(), box.max.x(), box.max.y(),
                    [&](const Entry& e) { fn(e.obstacle, e.box); });
}

template <class Fn>
void ObstacleIndex::for_each_surface_near(std::span<const Obstacle> obstacles, const Vec2& p,
                                          double radius, Fn&& fn) const {
  for_each_entry_in(
      p.x() - radius, p.y() - radius, p.x() + radius, p.y() + radius, [&](const Entry& e) {
        fn(e.obstacle, e.shape,
           e.shape == ObstacleShape::circle ? circle_surface_point(e.center, e.radius, p)
                                            : surface_point(obstacles[e.obstacle], p));
      });
}

template <class Fn>
void ObstacleIndex::for_each_entry_in(double qx0, double qy0, double qx1, double qy1,
                                      Fn&& fn) const {
  if (size_ == 0) return;
  if (!(qx1 >= min_x_ && qy1 >= min_y_ && qx0 <= min_x_ + cell_ * static_cast<double>(nx_) &&
        qy0 <= min_y_ + cell_ * static_cast<double>(ny_))) {
    return;  // outside the grid (or not finite)
  }
  const std::int64_t x0 = clamp_x(qx0), x1 = clamp_x(qx1);
  const std::int64_t y0 = clamp_y(qy0), y1 = clamp_y(qy1);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    // Cells x0..x1 of a row are consecutive, so are their entries: one run per row, in the
    // order cell by cell (no loop over the cells, most of them empty among sparse pillars).
    const std::int64_t row = cy * nx_;
    for (std::int64_t s = cell_start_[row + x0]; s < cell_start_[row + x1 + 1]; ++s) {
      const Entry& e = entries_[s];
      const Box& b = e.box;
      if (b.max.x() < qx0 || b.min.x() > qx1 || b.max.y() < qy0 || b.min.y() > qy1) continue;
      // Report k only from the cell holding the low corner of box ∩ query: once per query.
      // That cell is (clamp_x(max(b.min.x(), qx0)), clamp_y(...)), and since clamp_x and
      // clamp_y do not decrease, it is (max(first_x, x0), max(first_y, y0)), without dividing.
      if (std::max<std::int64_t>(e.first_x, x0) != e.cell_x ||
          std::max<std::int64_t>(e.first_y, y0) != cy) {
        continue;
      }
      fn(e);
    }
  }
}

}  // namespace ptnsb
