#pragma once
/// Nearest-neighbour queries for the collision-avoidance behaviour (6), near O(N) per step.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// A uniform grid over the followers' positions with square cells of side `cell`, rebuilt each
/// step by a counting sort (O(N), no allocation after the first build).
class NeighbourGrid {
 public:
  /// Rebuilds the grid for `points`; `cell` > 0 (the activation radius R is the natural choice).
  void build(const std::vector<Vec2>& points, double cell);

  struct Nearest {
    int index = -1;  ///< -1 when there is no other point
    double distance = kInfinity;
  };
  /// The nearest other point to points[i] (ties: the lowest index). Searches rings of cells
  /// outwards until no closer point can exist, so it is exact at any distance.
  Nearest nearest(int i) const;
  /// nearest(i) from a first guess, `hint` (another point's index, or -1): only the cells within
  /// the guess's distance of points[i] are scanned, so a near guess leaves a few cells and no
  /// ring search. The same point and distance as nearest(i), bit for bit.
  Nearest nearest(int i, int hint) const;

  /// Calls fn(j, distance) for every other point within `radius` of points[i] (any order).
  template <class Fn>
  void for_each_within(int i, double radius, Fn&& fn) const;

 private:
  std::int64_t cell_key(std::int64_t cx, std::int64_t cy) const { return cy * nx_ + cx; }
  /// Closest point to p (squared distance, index) among sorted slots [begin, end), skipping i.
  void scan(std::int64_t begin, std::int64_t end, int i, const Vec2& p, double& best_d2,
            int& best) const;
  const std::vector<Vec2>* points_ = nullptr;
  double cell_ = 1, inverse_cell_ = 1, min_x_ = 0, min_y_ = 0;
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::int64_t> cell_start_;  // size nx*ny + 1
  std::vector<int> sorted_;               // point indices by cell
  std::vector<Vec2> sorted_points_;       // points in the same order: queries read them linearly
  std::vector<std::int64_t> point_cell_;
  std::vector<std::int64_t> scratch_;
};

/// Up to this many points, nearest_by_scan() is quicker than building the grid and searching it
/// (the paper's 4 followers: no cells to fill or rings to search).
inline constexpr std::size_t kNearestByScanMax = 16;

/// NeighbourGrid::nearest(i) of the same points, bit for bit, by scanning every other point in
/// index order: the one of least squared distance (ties: the lowest index), at the square root
/// of it; none for a point i that is not finite (a point that is not finite is never nearest).
NeighbourGrid::Nearest nearest_by_scan(std::span<const Vec2> points, int i);

template <class Fn>
void NeighbourGrid::for_each_within(int i, double radius, Fn&& fn) const {
  const Vec2& p = (*points_)[i];
  const std::int64_t home = point_cell_[i];
  const std::int64_t hx = home % nx_, hy = home / nx_;
  const auto reach = static_cast<std::int64_t>(radius / cell_) + 1;
  const std::int64_t x0 = std::max<std::int64_t>(0, hx - reach);
  const std::int64_t x1 = std::min<std::int64_t>(nx_ - 1, hx + reach);
  for (std::int64_t cy = std::max<std::int64_t>(0, hy - reach);
       cy <= std::min<std::int64_t>(ny_ - 1, hy + reach); ++cy) {
    // The cells of one row are contiguous in the sorted order.
    for (std::int64_t s = cell_start_[cell_key(x0, cy)]; s < cell_start_[cell_key(x1, cy) + 1];
         ++s) {
      const int j = sorted_[s];
      if (j == i) continue;
      const double d = (sorted_points_[s] - p).norm();
      if (d <= radius) fn(j, d);
    }
  }
}

}  // namespace ptnsb
