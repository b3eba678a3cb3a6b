#include "ptnsb/sim/plant.hpp"

#include <algorithm>
#include <stdexcept>

namespace ptnsb {

void Plant::read_headings(std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
}

void Plant::set_angular_velocities(std::span<const double> angular_velocity) {
  if (std::any_of(angular_velocity.begin(), angular_velocity.end(),
                  [](double omega) { return omega != 0; })) {
    throw std::logic_error("Plant::set_angular_velocities: this plant's bodies do not turn");
  }
}

}  // namespace ptnsb
