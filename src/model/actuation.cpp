#include "ptnsb/model/actuation.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/model/model_error.hpp"

namespace ptnsb {

double lag_factor(const Actuation& actuation, double dt) {
  return actuation.lag > 0 ? std::exp(-dt / actuation.lag) : 0.0;
}

Vec2 actuation_noise(const Actuation& actuation, long step, int follower) {
  if (!(actuation.noise > 0)) return Vec2::Zero();
  // Uniform in the disc of radius `noise`.
  const std::array<double, 2> p =
      counter_unit_disc(actuation.seed, static_cast<std::uint64_t>(step),
                        static_cast<std::uint32_t>(follower), RandomStream::actuation_noise);
  return {actuation.noise * p[0], actuation.noise * p[1]};
}

void actuation_noises(const Actuation& actuation, long step, std::span<Vec2> out) {
  if (!(actuation.noise > 0)) {
    std::fill(out.begin(), out.end(), Vec2::Zero());
    return;
  }
  // A stack's worth of unit points at a time.
  std::array<std::array<double, 2>, 64> points;
  for (std::size_t i = 0; i < out.size(); i += points.size()) {
    const std::size_t count = std::min(points.size(), out.size() - i);
    counter_unit_discs(actuation.seed, static_cast<std::uint64_t>(step),
                       static_cast<std::uint32_t>(i), RandomStream::actuation_noise,
                       std::span(points).first(count));
    for (std::size_t j = 0; j < count; ++j) {
      out[i + j] = {actuation.noise * points[j][0], actuation.noise * points[j][1]};
    }
  }
}

void check_actuation(const Actuation& a) {
  if (!(a.noise >= 0) || !std::isfinite(a.noise)) {
    throw ModelError("actuation.noise", "expected a speed bound in m/s >= 0",
                     format_number(a.noise));
  }
  if (!(a.lag >= 0) || !std::isfinite(a.lag)) {
    throw ModelError("actuation.lag", "expected a time constant in seconds >= 0",
                     format_number(a.lag));
  }
}

std::string actuation_text(const Actuation& a, double dt) {
  std::string out = "noise " + format_number(a.noise) + " m/s, lag " + format_number(a.lag) + " s";
  if (a.lag > 0) out += " (a = " + format_number(lag_factor(a, dt)) + " per step)";
  return out + ", seed " + std::to_string(a.seed);
}

}  // namespace ptnsb
