#include "ptnsb/controller/neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace ptnsb {

void NeighbourGrid::build(const std::vector<Vec2>& points, double cell) {
  points_ = &points;
  const auto n = static_cast<std::int64_t>(points.size());
  double min_x = kInfinity, min_y = kInfinity, max_x = -kInfinity, max_y = -kInfinity;
  for (const Vec2& q : points) {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y())) continue;
    min_x = std::min(min_x, q.x());
    min_y = std::min(min_y, q.y());
    max_x = std::max(max_x, q.x());
    max_y = std::max(max_y, q.y());
  }
  if (min_x > max_x) min_x = max_x = min_y = max_y = 0;  // no finite point
  // Cells of side `cell`, grown if the box is sparse so the grid never has many more cells than
  // points: memory stays O(N) whatever the spread, and the ring search stays exact.
  cell_ = cell;
  const double width = max_x - min_x, height = max_y - min_y;
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  while ((std::floor(width / cell_) + 1) * (std::floor(height / cell_) + 1) > max_cells) {
    cell_ *= 2;
  }
  min_x_ = min_x;
  min_y_ = min_y;
  nx_ = static_cast<std::int64_t>(width / cell_) + 1;
  ny_ = static_cast<std::int64_t>(height / cell_) + 1;

  cell_start_.assign(nx_ * ny_ + 1, 0);
  point_cell_.resize(n);
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec2& q = points[i];
    std::int64_t key = 0;
    if (std::isfinite(q.x()) && std::isfinite(q.y())) {
      const auto cx = std::min(nx_ - 1, static_cast<std::int64_t>((q.x() - min_x_) / cell_));
      const auto cy = std::min(ny_ - 1, static_cast<std::int64_t>((q.y() - min_y_) / cell_));
      key = cell_key(cx, cy);
    }
    point_cell_[i] = key;
    ++cell_start_[key + 1];
  }
  for (std::int64_t c = 0; c < nx_ * ny_; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  std::vector<std::int64_t>& fill = scratch_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::int64_t i = 0; i < n; ++i) sorted_[fill[point_cell_[i]]++] = static_cast<int>(i);
}

NeighbourGrid::Nearest NeighbourGrid::nearest(int i) const {
  const std::vector<Vec2>& points = *points_;
  const Vec2& p = points[i];
  Nearest best;
  const std::int64_t home = point_cell_[i];
  const std::int64_t hx = home % nx_, hy = home / nx_;
  const std::int64_t max_ring = std::max(nx_, ny_);
  auto visit = [&](std::int64_t cx, std::int64_t cy) {
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) return;
    const std::int64_t key = cell_key(cx, cy);
    for (std::int64_t s = cell_start_[key]; s < cell_start_[key + 1]; ++s) {
      const int j = sorted_[s];
      if (j == i) continue;
      const double d = (points[j] - p).norm();
      if (d < best.distance || (d == best.distance && j < best.index)) best = {j, d};
    }
  };
  for (std::int64_t ring = 0; ring <= max_ring; ++ring) {
    if (ring == 0) {
      visit(hx, hy);
    } else {
      for (std::int64_t dx = -ring; dx <= ring; ++dx) {
        visit(hx + dx, hy - ring);
        visit(hx + dx, hy + ring);
      }
      for (std::int64_t dy = -ring + 1; dy <= ring - 1; ++dy) {
        visit(hx - ring, hy + dy);
        visit(hx + ring, hy + dy);
      }
    }
    // Any point in ring + 1 or beyond is at least ring * cell away.
    if (best.distance <= static_cast<double>(ring) * cell_) break;
  }
  return best;
}

NeighbourGrid::Nearest NeighbourGrid::nearest_brute_force(const std::vector<Vec2>& points, int i) {
  Nearest best;
  for (int j = 0; j < static_cast<int>(points.size()); ++j) {
    if (j == i) continue;
    const double d = (points[j] - points[i]).norm();
    if (d < best.distance || (d == best.distance && j < best.index)) best = {j, d};
  }
  return best;
}

}  // namespace ptnsb
