#include "ptnsb/geometry/neighbour_grid.hpp"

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
  inverse_cell_ = 1 / cell_;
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
  sorted_points_.resize(n);
  for (std::int64_t s = 0; s < n; ++s) sorted_points_[s] = points[sorted_[s]];
}

// Inlined into each search: it runs a few times per follower and step, on a handful of points.
[[gnu::always_inline]] inline void NeighbourGrid::scan(std::int64_t begin, std::int64_t end, int i,
                                                       const Vec2& p, double& best_d2,
                                                       int& best) const {
  for (std::int64_t s = begin; s < end; ++s) {
    const double d2 = (sorted_points_[s] - p).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && sorted_[s] < best)) {
      const int j = sorted_[s];
      if (j == i) continue;
      best_d2 = d2;
      best = j;
    }
  }
}

// Searches squares of cells of half-width k = 1, 2, ... around the home cell. Rows of cells are
// contiguous in the sorted order, so a square is a few linear scans. After the square of half-width
// k, every unscanned point lies beyond one of its sides that is not the grid's border: once the
// best distance is within the distance from p to the nearest such side, it is the exact nearest.
NeighbourGrid::Nearest NeighbourGrid::nearest(int i) const {
  const Vec2& p = (*points_)[i];
  if (!p.allFinite()) return {};  // the run's non-finite check reports it
  const std::int64_t home = point_cell_[i];
  const std::int64_t hx = home % nx_, hy = home / nx_;
  double best_d2 = kInfinity;
  int best = -1;
  auto scan_row = [&](std::int64_t cy, std::int64_t x0, std::int64_t x1) {
    if (cy < 0 || cy >= ny_) return;
    x0 = std::max<std::int64_t>(0, x0);
    x1 = std::min<std::int64_t>(nx_ - 1, x1);
    if (x0 > x1) return;
    scan(cell_start_[cell_key(x0, cy)], cell_start_[cell_key(x1, cy) + 1], i, p, best_d2, best);
  };
  for (std::int64_t k = 1;; ++k) {
    if (k == 1) {
      for (std::int64_t cy = hy - 1; cy <= hy + 1; ++cy) scan_row(cy, hx - 1, hx + 1);
    } else {
      scan_row(hy - k, hx - k, hx + k);
      scan_row(hy + k, hx - k, hx + k);
      for (std::int64_t cy = hy - k + 1; cy <= hy + k - 1; ++cy) {
        scan_row(cy, hx - k, hx - k);
        scan_row(cy, hx + k, hx + k);
      }
    }
    // Distance from p to the nearest side of the scanned square beyond which points may remain.
    double margin = kInfinity;
    if (hx - k > 0)
      margin = std::min(margin, p.x() - (min_x_ + static_cast<double>(hx - k) * cell_));
    if (hx + k < nx_ - 1) {
      margin = std::min(margin, min_x_ + static_cast<double>(hx + k + 1) * cell_ - p.x());
    }
    if (hy - k > 0)
      margin = std::min(margin, p.y() - (min_y_ + static_cast<double>(hy - k) * cell_));
    if (hy + k < ny_ - 1) {
      margin = std::min(margin, min_y_ + static_cast<double>(hy + k + 1) * cell_ - p.y());
    }
    if (margin == kInfinity || best_d2 <= margin * margin) break;
  }
  Nearest out;
  if (best >= 0) out = {best, std::sqrt(best_d2)};
  return out;
}

// With the guess at distance D, every point that can be nearer (or tie with it) lies in the cells
// that the square of half-width D around p meets: those alone are scanned, with no ring search.
// The square is widened by `slack` for the round-off of the cell a point was put in. A guess
// farther than the 3 x 3 cells around p leaves the ring search to nearest(i).
NeighbourGrid::Nearest NeighbourGrid::nearest(int i, int hint) const {
  const Vec2& p = (*points_)[i];
  if (!p.allFinite()) return {};
  if (hint < 0 || hint == i || static_cast<std::size_t>(hint) >= points_->size()) {
    return nearest(i);
  }
  // As scan() computes it (the sorted points are copies): a non-finite one never wins there.
  double best_d2 = ((*points_)[hint] - p).squaredNorm();
  if (!std::isfinite(best_d2)) return nearest(i);
  int best = hint;
  const double slack =
      1e-9 * (cell_ + std::abs(min_x_) + std::abs(min_y_) + std::abs(p.x()) + std::abs(p.y()));
  const double reach = std::sqrt(best_d2) + slack;
  // A product by 1 / cell_ may round differently from the quotient by a few ulps, which the
  // slack covers; a truncation is the floor of what is not clamped to cell 0.
  const auto cell_of = [&](double v, double low, std::int64_t count) {
    const double c = (v - low) * inverse_cell_;
    return c < 0                                 ? std::int64_t{0}
           : c >= static_cast<double>(count - 1) ? count - 1
                                                 : static_cast<std::int64_t>(c);
  };
  const std::int64_t x0 = cell_of(p.x() - reach, min_x_, nx_);
  const std::int64_t x1 = cell_of(p.x() + reach, min_x_, nx_);
  const std::int64_t y0 = cell_of(p.y() - reach, min_y_, ny_);
  const std::int64_t y1 = cell_of(p.y() + reach, min_y_, ny_);
  if ((x1 - x0 + 1) * (y1 - y0 + 1) > 25) return nearest(i);
  for (std::int64_t cy = y0; cy <= y1; ++cy) {
    scan(cell_start_[cell_key(x0, cy)], cell_start_[cell_key(x1, cy) + 1], i, p, best_d2, best);
  }
  return {best, std::sqrt(best_d2)};
}

NeighbourGrid::Nearest nearest_by_scan(std::span<const Vec2> points, int i) {
  const Vec2& p = points[static_cast<std::size_t>(i)];
  if (!p.allFinite()) return {};
  // As NeighbourGrid::scan() compares them: the same squared distances, so the same winner.
  double best_d2 = kInfinity;
  int best = -1;
  for (std::size_t j = 0; j < points.size(); ++j) {
    if (static_cast<int>(j) == i) continue;
    const double d2 = (points[j] - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<int>(j);
    }
  }
  NeighbourGrid::Nearest out;
  if (best >= 0) out = {best, std::sqrt(best_d2)};
  return out;
}

}  // namespace ptnsb
