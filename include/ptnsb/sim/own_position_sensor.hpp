#pragma once
/// The measurement of each follower's own position that its formation behaviour (7) reads
/// (`sensing:`, docs/imperfect-information.md): the true position d steps ago, the start before
/// t0 + d dt, plus the noise drawn for (step, follower). A stage of the Stepper: it sees every
/// state the plant gives and keeps the last d + 1 positions of every follower.
#include <cstddef>
#include <vector>

#include "ptnsb/model/state.hpp"

namespace ptnsb {

class OwnPositionSensor {
 public:
  /// `model` must outlive the sensor.
  explicit OwnPositionSensor(const Model& model);
  /// False when the model's sensing measures nothing (no delay, no noise): measure() is not
  /// called and State::own_position stays empty.
  bool active() const { return active_; }
  /// Delay in steps.
  long delay() const { return delay_; }
  /// Records `state`'s positions (of step state.step, from the plant) and sets
  /// state.own_position to the measurement of that step.
  void measure(State& state);

 private:
  const Model& model_;
  bool active_ = false;
  long delay_ = 0;
  std::size_t slots_ = 1;    // d + 1 positions per follower
  std::vector<Vec2> ring_;   // step k's positions at slot k % slots_, followers contiguous
  std::vector<Vec2> start_;  // the positions of step 0: the measurement before t0 + d dt
};

}  // namespace ptnsb
