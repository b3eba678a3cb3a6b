#pragma once
/// A measurement of every follower's position (`sensing:`, docs/imperfect-information.md): the
/// true position d steps ago, the start before t0 + d dt, plus the error drawn for (step,
/// follower). Two of them are stages of the Stepper, each keeping the last d + 1 positions of
/// every follower:
///   - own: what a follower's formation behaviour (7) reads as p_i (`localisation_delay`,
///     `localisation_noise`; State::own_position);
///   - seen: where (6), the safety layer, the liveness rule and a controller of one's own see
///     every follower (`delay`, `position_noise`).
#include <cstddef>
#include <vector>

#include "ptnsb/model/sensing.hpp"
#include "ptnsb/model/state.hpp"

namespace ptnsb {

class PositionSensor {
 public:
  enum class Of {
    own,   ///< a follower's own position, as (7) reads it
    seen,  ///< every follower as its neighbours see it
  };
  /// `model` must outlive the sensor.
  PositionSensor(const Model& model, Of what);
  /// False when the model's sensing measures the true positions for this use (no delay, no
  /// noise): measure() is not called.
  bool active() const { return active_; }
  /// Delay in steps.
  long delay() const { return delay_; }
  /// Records `state`'s positions (of step state.step, from the plant) and writes into `measured`
  /// the positions measured at that step.
  void measure(const State& state, std::vector<Vec2>& measured);

 private:
  const Model& model_;
  Of what_;
  bool active_ = false;
  long delay_ = 0;
  DiscNoise noise_;          // the sensing noise of this use, its constants worked out once
  std::vector<Vec2> draws_;  // this step's noise of every follower
  std::size_t slots_ = 1;    // d + 1 positions per follower
  std::vector<Vec2> ring_;   // step k's positions at slot k % slots_, followers contiguous
  std::vector<Vec2> start_;  // the positions of step 0: the measurement before t0 + d dt
};

}  // namespace ptnsb
