#include "ptnsb/sim/integrator_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ptnsb {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

IntegratorPlant::IntegratorPlant(const Model& model) {
  for (const Follower& f : model.followers) {
    position_.push_back(f.start);
    heading_.push_back(f.robot.heading);
  }
  velocity_.assign(position_.size(), Vec2::Zero());
  angular_velocity_.assign(position_.size(), 0.0);
}

void IntegratorPlant::read_headings(std::span<double> out) const {
  if (out.size() != heading_.size()) {
    throw std::invalid_argument("IntegratorPlant::read_headings: expected one slot per follower");
  }
  std::copy(heading_.begin(), heading_.end(), out.begin());
}

void IntegratorPlant::set_angular_velocities(std::span<const double> angular_velocity) {
  if (angular_velocity.size() != angular_velocity_.size()) {
    throw std::invalid_argument(
        "IntegratorPlant::set_angular_velocities: expected one per follower");
  }
  std::copy(angular_velocity.begin(), angular_velocity.end(), angular_velocity_.begin());
}

void IntegratorPlant::read_positions(std::span<Vec2> out) const {
  if (out.size() != position_.size()) {
    throw std::invalid_argument("IntegratorPlant::read_positions: expected one slot per follower");
  }
  std::copy(position_.begin(), position_.end(), out.begin());
}

void IntegratorPlant::set_velocities(std::span<const Vec2> velocity) {
  if (velocity.size() != velocity_.size()) {
    throw std::invalid_argument("IntegratorPlant::set_velocities: expected one per follower");
  }
  std::copy(velocity.begin(), velocity.end(), velocity_.begin());
}

void IntegratorPlant::step(double dt, long /*step*/, double /*time*/) {
  for (std::size_t i = 0; i < position_.size(); ++i) {
    position_[i] += dt * velocity_[i];
    heading_[i] += dt * angular_velocity_[i];
    if (std::abs(heading_[i]) > kPi)
      heading_[i] = std::remainder(heading_[i], 2 * kPi);  // as Box2DPlant
  }
}

}  // namespace ptnsb
