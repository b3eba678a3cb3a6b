#include "ptnsb/model/sensing.hpp"

#include <array>
#include <cmath>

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

namespace {

// A point of the disc of radius `bound` from two uniform numbers: uniform in it, or a Gaussian
// N(0, sigma^2 I_2) truncated to it (unbounded for an infinite bound).
Vec2 disc_sample(bool gaussian, double bound, double sigma, const std::array<double, 2>& u) {
  double radius = 0;
  if (!gaussian) {
    radius = bound * std::sqrt(u[0]);  // uniform in the disc: P(r <= s) = (s / b)^2
  } else {
    // |n| of N(0, sigma^2 I_2) is Rayleigh, P(r <= s) = 1 - exp(-s^2 / (2 sigma^2)): inverted on
    // [0, bound], so the truncation takes one draw and no rejection.
    const double mass =
        std::isfinite(bound) ? -std::expm1(-bound * bound / (2 * sigma * sigma)) : 1.0;
    radius = sigma * std::sqrt(-2 * std::log1p(-u[0] * mass));
  }
  const double angle = 2 * M_PI * u[1];
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

}  // namespace

Vec2 localisation_noise(const Sensing& sensing, long step, int follower) {
  const LocalisationNoise& noise = sensing.localisation_noise;
  if (!noise.active()) return Vec2::Zero();
  return disc_sample(
      noise.kind == LocalisationNoise::Kind::gaussian, noise.bound, noise.sigma,
      counter_uniform(sensing.seed, static_cast<std::uint64_t>(step),
                      static_cast<std::uint32_t>(follower), RandomStream::localisation_noise));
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
  const PositionNoise& noise = sensing.position_noise;
  if (!noise.random()) return Vec2::Zero();
  return disc_sample(
      noise.kind == PositionNoise::Kind::gaussian, noise.bound, noise.sigma,
      counter_uniform(sensing.seed, static_cast<std::uint64_t>(step),
                      static_cast<std::uint32_t>(follower), RandomStream::position_noise));
}

double sensing_error_bound(const Sensing& sensing, double dt, double body_speed) {
  const double noise = sensing.position_noise.active() ? sensing.position_noise.bound : 0.0;
  const long steps = sensing_delay_steps(sensing, dt);
  return steps > 0 ? noise + static_cast<double>(steps) * dt * body_speed : noise;
}

void check_sensing(const Sensing& s, double dt, double duration) {
  const std::string path = "sensing.";
  if (!(s.localisation_delay >= 0) || !std::isfinite(s.localisation_delay)) {
    throw ModelError(path + "localisation_delay", "expected a number of seconds >= 0",
                     format_number(s.localisation_delay));
  }
  if (std::isfinite(duration) && std::isfinite(dt) && dt > 0 &&
      localisation_delay_steps(s, dt) > std::lround(duration / dt)) {
    throw ModelError(path + "localisation_delay",
                     "expected at most time.duration = " + format_number(duration) +
                         " s: a follower would never receive a measurement of its own position",
                     format_number(s.localisation_delay));
  }
  const LocalisationNoise& noise = s.localisation_noise;
  const std::string noise_path = path + "localisation_noise";
  if (noise.kind == LocalisationNoise::Kind::uniform &&
      (!(noise.bound >= 0) || !std::isfinite(noise.bound))) {
    throw ModelError(noise_path,
                     "expected a number of metres >= 0 (the radius of a uniform disc) or "
                     "{gaussian: sigma, bound: b}",
                     format_number(noise.bound));
  }
  if (noise.kind == LocalisationNoise::Kind::gaussian) {
    if (!(noise.sigma >= 0) || !std::isfinite(noise.sigma)) {
      throw ModelError(noise_path + ".gaussian", "expected a standard deviation in metres >= 0",
                       format_number(noise.sigma));
    }
    if (!(noise.bound > 0)) {
      throw ModelError(
          noise_path + ".bound",
          "expected a number of metres > 0 (absent: no bound, which the check warns of)",
          format_number(noise.bound));
    }
  }
  if (!(s.delay >= 0) || !std::isfinite(s.delay)) {
    throw ModelError(path + "delay", "expected a number of seconds >= 0", format_number(s.delay));
  }
  if (std::isfinite(duration) && std::isfinite(dt) && dt > 0 &&
      sensing_delay_steps(s, dt) > std::lround(duration / dt)) {
    throw ModelError(path + "delay",
                     "expected at most time.duration = " + format_number(duration) +
                         " s: no measurement of a neighbour would arrive in the run",
                     format_number(s.delay));
  }
  const PositionNoise& position = s.position_noise;
  const std::string position_path = path + "position_noise";
  if (position.kind == PositionNoise::Kind::uniform &&
      (!(position.bound >= 0) || !std::isfinite(position.bound))) {
    throw ModelError(position_path,
                     "expected a number of metres >= 0 (the radius of a uniform disc), "
                     "{gaussian: sigma, bound: b} or {worst_case: b}",
                     format_number(position.bound));
  }
  if (position.kind == PositionNoise::Kind::worst_case &&
      (!(position.bound >= 0) || !std::isfinite(position.bound))) {
    throw ModelError(position_path + ".worst_case", "expected a number of metres >= 0",
                     format_number(position.bound));
  }
  if (position.kind == PositionNoise::Kind::gaussian) {
    if (!(position.sigma >= 0) || !std::isfinite(position.sigma)) {
      throw ModelError(position_path + ".gaussian", "expected a standard deviation in metres >= 0",
                       format_number(position.sigma));
    }
    if (!(position.bound > 0)) {
      throw ModelError(
          position_path + ".bound",
          "expected a number of metres > 0 (absent: no bound, which the check warns of)",
          format_number(position.bound));
    }
  }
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
