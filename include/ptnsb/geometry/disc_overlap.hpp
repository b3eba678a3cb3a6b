#pragma once
/// The first two discs that overlap: the check that no two followers start overlapping, for the
/// scene compiler and the procedural scenes' layouts alike.
#include <optional>
#include <span>
#include <vector>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// Two discs i and j (j < i) whose centres are `distance` <= `limit` = r_i + r_j apart.
struct DiscOverlap {
  int i = 0;
  int j = 0;
  double distance = 0;
  double limit = 0;
};

/// The first pair of discs with |c_i - c_j| <= r_i + r_j (touching counts), in the order of i,
/// or none. `radii` has one entry per centre, and `max_radius` >= every radius bounds the search
/// (a NeighbourGrid of cell 2 max_radius: O(N) for spread-out discs).
std::optional<DiscOverlap> first_disc_overlap(const std::vector<Vec2>& centres,
                                              std::span<const double> radii, double max_radius);

}  // namespace ptnsb
