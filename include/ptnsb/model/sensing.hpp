#pragma once
/// What a follower knows of its own position (the scene's `sensing:` section,
/// docs/imperfect-information.md): the formation behaviour (7) reads p_i as measured, d steps
/// late and with noise; (6), the safety layer and the liveness rule read relative positions, and
/// the judge (contacts, verdicts, errors) the true ones. Absent, every run is bit-identical to a
/// run without the section.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "ptnsb/base/counter_random.hpp"
#include "ptnsb/geometry/vec2.hpp"

namespace ptnsb {

/// The error of a follower's measurement of its own position, drawn afresh at every step.
struct LocalisationNoise {
  enum class Kind {
    none,      ///< no noise (also a bound of 0)
    uniform,   ///< uniform in the disc of radius `bound`
    gaussian,  ///< N(0, sigma^2 I_2), truncated to the disc of radius `bound` (infinite: none)
  };
  Kind kind = Kind::none;
  double bound = 0;  ///< m: the disc's radius; infinite for an untruncated Gaussian
  double sigma = 0;  ///< m: the Gaussian's standard deviation per axis
  bool active() const {
    return kind != Kind::none && bound > 0 && !(kind == Kind::gaussian && sigma == 0);
  }
};

/// The error of every measurement of a neighbour's or an obstacle's position, drawn afresh at every
/// step (`sensing.position_noise`, docs/imperfect-information.md, "Sensing neighbours and
/// obstacles").
struct PositionNoise {
  enum class Kind {
    none,        ///< no noise (also a bound of 0)
    uniform,     ///< each follower is seen displaced uniformly in the disc of radius `bound`
    gaussian,    ///< N(0, sigma^2 I_2), truncated to the disc of radius `bound` (infinite: none)
    worst_case,  ///< the adversary: every measured distance `bound` too long at each end (a pair
                 ///< 2 bound farther apart than it is, an obstacle bound farther)
  };
  Kind kind = Kind::none;
  double bound = 0;  ///< m: the disc's radius; infinite for an untruncated Gaussian
  double sigma = 0;  ///< m: the Gaussian's standard deviation per axis
  bool active() const {
    return kind != Kind::none && bound > 0 && !(kind == Kind::gaussian && sigma == 0);
  }
  /// True for the random kinds (uniform, gaussian) when active: each step draws a displacement.
  bool random() const { return active() && kind != Kind::worst_case; }
};

/// The cap on (7)'s per-step gain kappa = 1 - decay = dt psi (docs/imperfect-information.md, "The
/// gain cap").
struct GainCap {
  enum class Kind {
    none,       ///< kappa as the prescribed-time gain makes it (default)
    value,      ///< kappa <= value, a number in (0, 1)
    automatic,  ///< `auto`: kappa <= 0.9 levin_may_bound(d) for the localisation delay d
  };
  Kind kind = Kind::none;
  double value = 0;
};

/// The `sensing:` section as the scene gives it.
struct Sensing {
  bool given = false;             ///< the scene has a `sensing:` section
  double localisation_delay = 0;  ///< s: how late p_i reaches follower i's (7)
  LocalisationNoise localisation_noise;
  std::uint64_t seed = 1;  ///< keys every random value (base/counter_random.hpp)
  GainCap gain_cap;
  /// s: the age of every measurement of the neighbours and obstacles that (6), the safety layer
  /// and the liveness rule read (whole steps of dt)
  double delay = 0;
  PositionNoise position_noise;
  /// The safety layer widens its separations by the measurements' error bound
  /// (sensing_error_bound()); false: it does not, and the guarantee is lost (for tests).
  bool inflate = true;
};

/// Every key of `sensing:`, in the order docs list them.
inline constexpr std::string_view kSensingKeys[] = {"localisation_delay",
                                                    "localisation_noise",
                                                    "seed",
                                                    "gain_cap",
                                                    "delay",
                                                    "position_noise",
                                                    "inflate"};

/// The delay in whole steps: round(localisation_delay / dt).
long localisation_delay_steps(const Sensing& sensing, double dt);

/// True when (7) reads anything but the true position: a delay of at least one step, or noise.
/// False (State::own_position stays empty, the run bit-identical) otherwise.
bool measures_own_position(const Sensing& sensing, double dt);

/// The age of the neighbours' and obstacles' measurements in whole steps: round(delay / dt).
long sensing_delay_steps(const Sensing& sensing, double dt);

/// True when (6), the safety layer and the liveness rule read anything but the true positions: a
/// sensing delay of at least one step, or position noise of any kind.
bool senses_neighbours(const Sensing& sensing, double dt);

/// True when they read positions other than the true ones (a delay, or random position noise):
/// the Stepper then measures every follower's seen position (NeighbourSensor).
bool measures_seen_positions(const Sensing& sensing, double dt);

/// One disc noise of `sensing:` (uniform in the disc, or a Gaussian truncated to it) with its
/// constants worked out once, for a loop that draws it for every follower at every step: draw()
/// gives what position_noise() and localisation_noise() give, bit for bit.
class DiscNoise {
 public:
  DiscNoise() = default;  ///< no noise: draw() is zero
  explicit DiscNoise(const LocalisationNoise& noise);
  /// Zero for the worst case too (it is not drawn: the safety layer widens by its bound).
  explicit DiscNoise(const PositionNoise& noise);
  bool active() const { return active_; }
  /// The error for (seed; step, follower) on `stream`; zero when not active.
  Vec2 draw(std::uint64_t seed, long step, int follower, RandomStream stream) const;
  /// draw() of the followers 0, 1, ..., out.size() - 1 at one step, into `out`, bit for bit
  /// (sixteen at a time: counter_unit_discs()).
  void draw_all(std::uint64_t seed, long step, RandomStream stream, std::span<Vec2> out) const;

 private:
  Vec2 from_unit_disc(const std::array<double, 2>& p) const;
  DiscNoise(bool active, bool gaussian, double bound, double sigma);
  bool active_ = false, gaussian_ = false;
  double bound_ = 0, sigma_ = 0;
  double mass_ = 1;  // a truncated Gaussian's: P(|n| <= bound) of the untruncated one
};

/// The displacement follower j is seen with at step k by everyone who measures it (m): a pure
/// function of (seed; step, follower), RandomStream::position_noise. Zero unless random.
Vec2 position_noise(const Sensing& sensing, long step, int follower);

/// The largest error of one end of a measurement (m): the position noise's bound plus how far a
/// body moves over the sensing delay at `body_speed` (its command bound plus its disturbances),
/// d dt body_speed. Infinite for an unbounded Gaussian. A pair's distance is seen within twice
/// this of the true one, an obstacle's within once (docs/imperfect-information.md).
double sensing_error_bound(const Sensing& sensing, double dt, double body_speed);

/// The stability bound of x_{k+1} = x_k - kappa x_{k-d} (Levin and May, 1976): the recurrence is
/// asymptotically stable iff 0 < kappa < 2 cos(d pi / (2 d + 1)); 2 at d = 0, 1 at d = 1, about
/// pi / (2 d) for large d.
double levin_may_bound(long delay_steps);

/// The largest kappa (7) may use under `sensing.gain_cap`, for a delay of d steps: the value,
/// 0.9 levin_may_bound(d) for `auto`, infinity for none (no cap).
double kappa_cap(const Sensing& sensing, long delay_steps);

/// The error of follower i's measurement of its own position at step k (m): a pure function of
/// (seed; step, follower), RandomStream::localisation_noise, so the thread count and the order of
/// draws change no bit. Zero when the noise is off.
Vec2 localisation_noise(const Sensing& sensing, long step, int follower);

/// Throws ModelError (`sensing.localisation_delay`, ...) for values out of bounds: a delay that
/// is negative, not finite or longer than the run (`duration`, s); a noise bound or sigma that is
/// negative or not finite (an unbounded Gaussian is allowed: the check warns); a gain cap outside
/// (0, 1).
void check_sensing(const Sensing& sensing, double dt, double duration);

/// The section as it reads in the check report: "delay 0.1 s (100 steps), noise uniform 0.01 m,
/// seed 1, gain_cap none".
std::string sensing_text(const Sensing& sensing, double dt);

/// The neighbours' and obstacles' part as it reads in the check report: "delay 0.02 s (2 steps),
/// position noise uniform in a disc of 0.01 m, inflation on".
std::string neighbour_sensing_text(const Sensing& sensing, double dt);

}  // namespace ptnsb
