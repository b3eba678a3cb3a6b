#include "ptnsb/sim/position_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace ptnsb {

PositionSensor::PositionSensor(const Model& model, Of what) : model_(model), what_(what) {
  const Sensing& s = model.sensing;
  const double delay = what == Of::own ? s.localisation_delay : s.delay;
  // The Stepper validates the model after its members are made: a model that check_sensing()
  // refuses (a delay beyond the run, a dt that is not a number > 0) allocates nothing here.
  if (!(model.dt > 0) || !std::isfinite(model.dt) || !(delay >= 0) || !(delay <= model.duration)) {
    return;
  }
  active_ =
      what == Of::own ? measures_own_position(s, model.dt) : measures_seen_positions(s, model.dt);
  delay_ =
      what == Of::own ? localisation_delay_steps(s, model.dt) : sensing_delay_steps(s, model.dt);
  if (delay_ > model.step_count()) active_ = false;  // refused by validate() next
  if (!active_) return;
  noise_ = what == Of::own ? DiscNoise(s.localisation_noise) : DiscNoise(s.position_noise);
  slots_ = static_cast<std::size_t>(delay_) + 1;
  ring_.resize(slots_ * static_cast<std::size_t>(model.follower_count()));
}

void PositionSensor::measure(const State& state, std::vector<Vec2>& measured) {
  const auto n = static_cast<std::size_t>(model_.follower_count());
  const long k = state.step;
  if (k == 0) start_ = state.position;
  std::copy(
      state.position.begin(), state.position.end(),
      ring_.begin() + static_cast<std::ptrdiff_t>((static_cast<std::size_t>(k) % slots_) * n));
  const Vec2* late = k >= delay_
                         ? ring_.data() + (static_cast<std::size_t>(k - delay_) % slots_) * n
                         : start_.data();
  measured.resize(n);
  const std::uint64_t seed = model_.sensing.seed;
  const RandomStream stream =
      what_ == Of::own ? RandomStream::localisation_noise : RandomStream::position_noise;
  draws_.resize(n);
  noise_.draw_all(seed, k, stream, draws_);
  // Zero is added without noise too: a -0 coordinate reads +0, as it always has.
  for (std::size_t i = 0; i < n; ++i) measured[i] = late[i] + draws_[i];
}

}  // namespace ptnsb
