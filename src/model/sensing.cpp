#include "ptnsb/model/sensing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/base/number_format.hpp"
#include "ptnsb/model/model_error.hpp"

namespace ptnsb {

long localisation_delay_steps(const Sensing& sensing, double dt) {
  return std::lround(sensing.localisation_delay / dt);
}

bool measures_own_position(const Sensing& sensing, double dt) {
  return localisation_delay_steps(sensing, dt) > 0 || sensing.localisation_noise.active();
}

double levin_may_bound(long delay_steps) {
  const double d = static_cast<double>(delay_steps);
  return 2 * std::cos(d * M_PI / (2 * d + 1));
}

double kappa_cap(const Sensing& sensing, long delay_steps) {
  switch (sensing.gain_cap.kind) {
    case GainCap::Kind::none:
      return kInfinity;
    case GainCap::Kind::value:
      return sensing.gain_cap.value;
    case GainCap::Kind::automatic:
      return 0.9 * levin_may_bound(delay_steps);
  }
  return kInfinity;
}

DiscNoise::DiscNoise(bool active, bool gaussian, double bound, double sigma)
    : active_(active), gaussian_(gaussian), bound_(bound), sigma_(sigma) {
  // The Rayleigh law's mass on [0, bound], inverted by draw(): once per run, not per draw.
  if (active_ && gaussian_ && std::isfinite(bound_)) {
    mass_ = -std::expm1(-bound_ * bound_ / (2 * sigma_ * sigma_));
  }
}

DiscNoise::DiscNoise(const LocalisationNoise& noise)
    : DiscNoise(noise.active(), noise.kind == LocalisationNoise::Kind::gaussian, noise.bound,
                noise.sigma) {}

DiscNoise::DiscNoise(const PositionNoise& noise)
    : DiscNoise(noise.random(), noise.kind == PositionNoise::Kind::gaussian, noise.bound,
                noise.sigma) {}

// A point of the disc of radius `bound`: uniform in it, or a Gaussian N(0, sigma^2 I_2) truncated
// to it (unbounded for an infinite bound), from a point p uniform in the unit disc.
Vec2 DiscNoise::draw(std::uint64_t seed, long step, int follower, RandomStream stream) const {
  if (!active_) return Vec2::Zero();
  return from_unit_disc(counter_unit_disc(seed, static_cast<std::uint64_t>(step),
                                          static_cast<std::uint32_t>(follower), stream));
}

void DiscNoise::draw_all(std::uint64_t seed, long step, RandomStream stream,
                         std::span<Vec2> out) const {
  if (!active_) {
    std::fill(out.begin(), out.end(), Vec2::Zero());
    return;
  }
  // A stack's worth of unit points at a time.
  std::array<std::array<double, 2>, 64> points;
  for (std::size_t i = 0; i < out.size(); i += points.size()) {
    const std::size_t count = std::min(points.size(), out.size() - i);
    counter_unit_discs(seed, static_cast<std::uint64_t>(step), static_cast<std::uint32_t>(i),
                       stream, std::span(points).first(count));
    for (std::size_t j = 0; j < count; ++j) out[i + j] = from_unit_disc(points[j]);
  }
}

Vec2 DiscNoise::from_unit_disc(const std::array<double, 2>& p) const {
  if (!gaussian_) return {bound_ * p[0], bound_ * p[1]};  // uniform in the disc of radius bound
  // |n| of N(0, sigma^2 I_2) is Rayleigh, P(r <= s) = 1 - exp(-s^2 / (2 sigma^2)): inverted on
  // [0, bound] at s = |p|^2, which is uniform in (0, 1) and independent of p's direction, so the
  // truncation takes one point and the direction is p / |p|.
  const double s = p[0] * p[0] + p[1] * p[1];
  const double scale = sigma_ * std::sqrt(-2 * std::log1p(-s * mass_) / s);
  return {scale * p[0], scale * p[1]};
}

Vec2 localisation_noise(const Sensing& sensing, long step, int follower) {
  return DiscNoise(sensing.localisation_noise)
      .draw(sensing.seed, step, follower, RandomStream::localisation_noise);
}

long sensing_delay_steps(const Sensing& sensing, double dt) {
  return std::lround(sensing.delay / dt);
}

bool senses_neighbours(const Sensing& sensing, double dt) {
  return sensing_delay_steps(sensing, dt) > 0 || sensing.position_noise.active();
}

bool measures_seen_positions(const Sensing& sensing, double dt) {
  return sensing_delay_steps(sensing, dt) > 0 || sensing.position_noise.random();
}

Vec2 position_noise(const Sensing& sensing, long step, int follower) {
  return DiscNoise(sensing.position_noise)
      .draw(sensing.seed, step, follower, RandomStream::position_noise);
}

double sensing_error_bound(const Sensing& sensing, double dt, double body_speed) {
  const double noise = sensing.position_noise.active() ? sensing.position_noise.bound : 0.0;
  const long steps = sensing_delay_steps(sensing, dt);
  return steps > 0 ? noise + static_cast<double>(steps) * dt * body_speed : noise;
}

namespace {

// A delay of `sensing:` (`key`): a number of seconds >= 0, of at most the run's steps (`steps`,
// rounded), else `never` says what would not arrive.
void check_delay(double seconds, long steps, double dt, double duration, const std::string& key,
                 const std::string& never) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) {
    throw ModelError(key, "expected a number of seconds >= 0", format_number(seconds));
  }
  if (std::isfinite(duration) && std::isfinite(dt) && dt > 0 &&
      steps > std::lround(duration / dt)) {
    throw ModelError(key,
                     "expected at most time.duration = " + format_number(duration) + " s: " + never,
                     format_number(seconds));
  }
}

// A disc noise of `sensing:` (LocalisationNoise or PositionNoise, at `key`): a uniform disc's
// radius, a worst case's bound (PositionNoise) >= 0 and finite; a Gaussian's sigma >= 0 and its
// bound > 0. `forms` lists what the key accepts, for the uniform disc's message.
template <class Noise>
void check_disc_noise(const Noise& noise, const std::string& key, const std::string& forms) {
  if (noise.kind == Noise::Kind::uniform && (!(noise.bound >= 0) || !std::isfinite(noise.bound))) {
    throw ModelError(key, "expected a number of metres >= 0 (the radius of a uniform disc)" + forms,
                     format_number(noise.bound));
  }
  if constexpr (std::is_same_v<Noise, PositionNoise>) {
    if (noise.kind == Noise::Kind::worst_case &&
        (!(noise.bound >= 0) || !std::isfinite(noise.bound))) {
      throw ModelError(key + ".worst_case", "expected a number of metres >= 0",
                       format_number(noise.bound));
    }
  }
  if (noise.kind == Noise::Kind::gaussian) {
    if (!(noise.sigma >= 0) || !std::isfinite(noise.sigma)) {
      throw ModelError(key + ".gaussian", "expected a standard deviation in metres >= 0",
                       format_number(noise.sigma));
    }
    if (!(noise.bound > 0)) {
      throw ModelError(
          key + ".bound",
          "expected a number of metres > 0 (absent: no bound, which the check warns of)",
          format_number(noise.bound));
    }
  }
}

}  // namespace

void check_sensing(const Sensing& s, double dt, double duration) {
  const std::string path = "sensing.";
  check_delay(s.localisation_delay, localisation_delay_steps(s, dt), dt, duration,
              path + "localisation_delay",
              "a follower would never receive a measurement of its own position");
  check_disc_noise(s.localisation_noise, path + "localisation_noise",
                   " or {gaussian: sigma, bound: b}");
  check_delay(s.delay, sensing_delay_steps(s, dt), dt, duration, path + "delay",
              "no measurement of a neighbour would arrive in the run");
  check_disc_noise(s.position_noise, path + "position_noise",
                   ", {gaussian: sigma, bound: b} or {worst_case: b}");
  if (s.gain_cap.kind == GainCap::Kind::value && !(s.gain_cap.value > 0 && s.gain_cap.value < 1)) {
    throw ModelError(path + "gain_cap", "expected a number in (0, 1) or auto",
                     format_number(s.gain_cap.value));
  }
}

std::string sensing_text(const Sensing& s, double dt) {
  std::string out = "localisation delay " + format_number(s.localisation_delay) + " s (" +
                    std::to_string(localisation_delay_steps(s, dt)) + " steps), noise ";
  const LocalisationNoise& noise = s.localisation_noise;
  if (!noise.active()) {
    out += "none";
  } else if (noise.kind == LocalisationNoise::Kind::uniform) {
    out += "uniform in a disc of " + format_number(noise.bound) + " m";
  } else {
    out += "gaussian sigma " + format_number(noise.sigma) + " m, " +
           (std::isfinite(noise.bound) ? "bound " + format_number(noise.bound) + " m"
                                       : std::string("no bound"));
  }
  out += ", seed " + std::to_string(s.seed) + ", gain_cap ";
  switch (s.gain_cap.kind) {
    case GainCap::Kind::none:
      out += "none";
      break;
    case GainCap::Kind::value:
      out += format_number(s.gain_cap.value);
      break;
    case GainCap::Kind::automatic:
      out += "auto (" + format_number(kappa_cap(s, localisation_delay_steps(s, dt))) + ")";
      break;
  }
  return out;
}

std::string neighbour_sensing_text(const Sensing& s, double dt) {
  std::string out = "delay " + format_number(s.delay) + " s (" +
                    std::to_string(sensing_delay_steps(s, dt)) + " steps), position noise ";
  const PositionNoise& noise = s.position_noise;
  if (!noise.active()) {
    out += "none";
  } else if (noise.kind == PositionNoise::Kind::uniform) {
    out += "uniform in a disc of " + format_number(noise.bound) + " m";
  } else if (noise.kind == PositionNoise::Kind::worst_case) {
    out += "worst case " + format_number(noise.bound) +
           " m (every distance seen that much longer "
           "at each end)";
  } else {
    out += "gaussian sigma " + format_number(noise.sigma) + " m, " +
           (std::isfinite(noise.bound) ? "bound " + format_number(noise.bound) + " m"
                                       : std::string("no bound"));
  }
  out += s.inflate ? ", inflation on" : ", inflation off";
  return out;
}

}  // namespace ptnsb
