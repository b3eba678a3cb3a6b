#include "ptnsb/sim/seen_position_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace ptnsb {

SeenPositionSensor::SeenPositionSensor(const Model& model) : model_(model) {
  // The Stepper validates the model after its members are made: a model that check_sensing()
  // refuses allocates nothing here.
  if (!(model.dt > 0) || !std::isfinite(model.dt) || !(model.sensing.delay >= 0) ||
      !(model.sensing.delay <= model.duration)) {
    return;
  }
  active_ = measures_seen_positions(model.sensing, model.dt);
  delay_ = sensing_delay_steps(model.sensing, model.dt);
  if (delay_ > model.step_count()) active_ = false;  // refused by validate() next
  if (!active_) return;
  slots_ = static_cast<std::size_t>(delay_) + 1;
  ring_.resize(slots_ * static_cast<std::size_t>(model.follower_count()));
}

void SeenPositionSensor::measure(const State& state, std::vector<Vec2>& seen) {
  const auto n = static_cast<std::size_t>(model_.follower_count());
  const long k = state.step;
  if (k == 0) start_ = state.position;
  std::copy(
      state.position.begin(), state.position.end(),
      ring_.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(k) % slots_) * n));
  const Vec2* late = k >= delay_
                         ? ring_.data() + (static_cast<std::size_t>(k - delay_) % slots_) * n
                         : start_.data();
  seen.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    seen[i] = late[i] + position_noise(model_.sensing, k, static_cast<int>(i));
  }
}

}  // namespace ptnsb
