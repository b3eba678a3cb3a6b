#pragma once
/// Nearest-neighbour queries for the collision-avoidance behaviour (6), near O(N) per step.
#include <cstdint>
#include <vector>

#include "ptnsb/model/types.hpp"

namespace ptnsb {

/// A uniform grid over the followers' positions with square cells of side `cell`, rebuilt each
/// step by a counting sort (O(N), no allocation after the first build).
class NeighbourGrid {
 public:
  /// Rebuilds the grid for `points`; `cell` > 0 (the activation radius R is the natural choice).
  void build(const std::vector<Vec2>& points, double cell);

  struct Nearest {
    int index = -1;             ///< -1 when there is no other point
    double distance = kInfinity;
  };
  /// The nearest other point to points[i] (ties: the lowest index). Searches rings of cells
  /// outwards until no closer point can exist, so it is exact at any distance.
  Nearest nearest(int i) const;

  /// Brute-force reference for tests: O(N).
  static Nearest nearest_brute_force(const std::vector<Vec2>& points, int i);

 private:
  std::int64_t cell_key(std::int64_t cx, std::int64_t cy) const { return cy * nx_ + cx; }
  const std::vector<Vec2>* points_ = nullptr;
  double cell_ = 1, min_x_ = 0, min_y_ = 0;
  std::int64_t nx_ = 1, ny_ = 1;
  std::vector<std::int64_t> cell_start_;  // size nx*ny + 1
  std::vector<int> sorted_;               // point indices by cell
  std::vector<std::int64_t> point_cell_;
};

}  // namespace ptnsb
