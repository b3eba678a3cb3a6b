#pragma once
/// How a body carries out its command (the scene's `actuation:` section,
/// docs/imperfect-information.md, "Actuation"): a first-order lag from the command to the velocity
/// and a bounded velocity error. Absent, every run is bit-identical to a run without the section.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// The `actuation:` section as the scene gives it.
struct Actuation {
  bool given = false;  ///< the scene has an `actuation:` section
  /// m/s: a bound on the velocity error, drawn uniformly in the disc of this radius for every
  /// body and step (RandomStream::actuation_noise)
  double noise = 0;
  /// s: the time constant of the first-order lag from command to velocity: over a step the
  /// actuator's velocity is x_k = a x_{k-1} + (1 - a) u_k, a = exp(-dt / lag); 0: none
  double lag = 0;
  std::uint64_t seed = 1;  ///< keys the noise (base/counter_random.hpp)
  bool active() const { return noise > 0 || lag > 0; }
};

/// Every key of `actuation:`, in the order docs list them.
inline constexpr std::string_view kActuationKeys[] = {"noise", "lag", "seed"};

/// a = exp(-dt / lag), the share of the previous velocity kept over one step; 0 without a lag.
double lag_factor(const Actuation& actuation, double dt);

/// The velocity error of follower i's body at step k (m/s): a pure function of (seed; step,
/// follower), uniform in the disc of radius `noise`. Zero without noise.
Vec2 actuation_noise(const Actuation& actuation, long step, int follower);

/// actuation_noise() of the followers 0, 1, ..., out.size() - 1 at step k, into `out`, bit for
/// bit (four at a time).
void actuation_noises(const Actuation& actuation, long step, std::span<Vec2> out);

/// Throws ModelError (`actuation.noise`, `actuation.lag`) for values that are negative or not
/// finite.
void check_actuation(const Actuation& actuation);

/// The section as it reads in the check report: "noise 0.05 m/s, lag 0.02 s (a = 0.607), seed 1".
std::string actuation_text(const Actuation& actuation, double dt);

}  // namespace ptnsb
