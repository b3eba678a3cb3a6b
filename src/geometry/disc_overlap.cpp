#include "ptnsb/geometry/disc_overlap.hpp"

#include <algorithm>

#include "ptnsb/geometry/neighbour_grid.hpp"

namespace ptnsb {

std::optional<DiscOverlap> first_disc_overlap(const std::vector<Vec2>& centres,
                                              std::span<const double> radii, double max_radius) {
  if (centres.size() < 2) return std::nullopt;
  const double reach = 2 * max_radius;
  NeighbourGrid grid;
  grid.build(centres, std::max(reach, 1e-9));
  std::optional<DiscOverlap> found;
  for (int i = 0; i < static_cast<int>(centres.size()) && !found; ++i) {
    grid.for_each_within(i, reach, [&](int j, double d) {
      const double r_ij = radii[i] + radii[j];
      if (!found && j < i && d <= r_ij) found = DiscOverlap{i, j, d, r_ij};
    });
  }
  return found;
}

}  // namespace ptnsb
